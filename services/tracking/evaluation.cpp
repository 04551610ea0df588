#include "tracking/evaluation.h"

#include <cmath>
#include <cstdio>

#include "common/geometry.h"

namespace magdot::tracking {

void ErrorStats::add(double e) {
  ++n;
  last = e;
  sum += e;
  sum2 += e * e;
  max_abs = std::max(max_abs, std::abs(e));
}

void ErrorStats::add(double e, const std::optional<double>& sigma) {
  add(e);
  if (!sigma) return;
  ++with_sigma;
  if (std::abs(e) <= 2.0 * *sigma) ++within_2sigma;
}

double ErrorStats::within_2sigma_fraction() const {
  return with_sigma ? double(within_2sigma) / double(with_sigma) : std::nan("");
}

double ErrorStats::rmse() const { return n ? std::sqrt(sum2 / n) : 0.0; }

std::map<std::string, JointEvaluation> evaluate(const std::vector<AngleRow>& truth,
                                                const std::vector<AngleRow>& angles, double skip_s) {
  // Times are matched at the microsecond the CSV files carry.
  auto key = [](const AngleRow& r) { return std::make_pair(std::llround(r.t_s * 1e6), r.joint); };
  std::map<std::pair<long long, std::string>, const AngleRow*> est;
  for (const auto& a : angles) est[key(a)] = &a;
  std::map<std::string, JointEvaluation> out;
  for (const auto& t : truth) {
    if (t.t_s < skip_s) continue;
    JointEvaluation& e = out[t.joint];
    ++e.truth_rows;
    const auto it = est.find(key(t));
    if (it == est.end()) continue;
    ++e.matched;
    e.theta.add(it->second->theta_deg - t.theta_deg, it->second->sigma_theta_deg);
    if (t.phi_deg && it->second->phi_deg) {
      e.has_phi = true;
      e.phi.add(wrap_deg(*it->second->phi_deg - *t.phi_deg), it->second->sigma_phi_deg);
    }
  }
  return out;
}

std::string format_evaluation(const std::map<std::string, JointEvaluation>& ev) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-14s %-6s %8s %10s %10s %10s %9s %14s\n", "joint", "angle", "rows", "rmse_deg",
                "mean_deg", "max_deg", "coverage", "within_2sigma");
  s += buf;
  for (const auto& [id, e] : ev) {
    for (int k = 0; k < (e.has_phi ? 2 : 1); ++k) {
      const ErrorStats& st = k == 0 ? e.theta : e.phi;
      char within[32] = "-";
      if (st.with_sigma) std::snprintf(within, sizeof within, "%.1f%%", 100.0 * st.within_2sigma_fraction());
      std::snprintf(buf, sizeof buf, "%-14s %-6s %8ld %10.3f %10.3f %10.3f %8.1f%% %14s\n", id.c_str(),
                    k == 0 ? "theta" : "phi", st.n, st.rmse(), st.mean(), st.max_abs, 100.0 * e.coverage(), within);
      s += buf;
    }
  }
  return s;
}

}  // namespace magdot::tracking
