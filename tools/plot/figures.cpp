#include "plot/figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "common/csv.h"
#include "common/error.h"
#include "common/geometry.h"
#include "common/results_csv.h"
#include "plot/gnuplot.h"
#include "tracking/joint_tracker.h"

namespace magdot::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// What `flagged` marks: the bits that say a frame is doubtful; a restart
// of the track (bit 2) is drawn apart.
constexpr unsigned long kDoubtful =
    tracking::kQualityResidual | tracking::kQualitySaturated | tracking::kQualityInterference;

struct Row {
  double t = 0, angle[2] = {kNaN, kNaN}, sigma[2] = {kNaN, kNaN}, truth[2] = {kNaN, kNaN}, bound[2] = {kNaN, kNaN};
  unsigned long quality = 0;
  bool dof2 = false;
  double error(int a) const { return a == 0 ? angle[0] - truth[0] : wrap_deg(angle[1] - truth[1]); }
};

long long key(double t_s) { return std::llround(t_s * 1e6); }

double optional_number(const CsvReader& in, long c) { return c < 0 || in.empty(static_cast<size_t>(c)) ? kNaN : in.number(static_cast<size_t>(c)); }

// The angles CSV, per joint in time order.
std::map<std::string, std::vector<Row>> read_rows(const std::string& path) {
  CsvReader in(path);
  const size_t c_t = in.require("t_s"), c_j = in.require("joint"), c_th = in.require("theta_deg");
  const long c_ph = in.optional("phi_deg"), c_st = in.optional("sigma_theta_deg"), c_sp = in.optional("sigma_phi_deg");
  const long c_q = in.optional("quality");
  std::map<std::string, std::vector<Row>> rows;
  while (in.next()) {
    Row r;
    r.t = in.number(c_t);
    r.angle[0] = in.number(c_th);
    r.angle[1] = optional_number(in, c_ph);
    r.dof2 = !std::isnan(r.angle[1]);
    r.sigma[0] = optional_number(in, c_st);
    r.sigma[1] = optional_number(in, c_sp);
    if (c_q >= 0 && !in.empty(static_cast<size_t>(c_q))) r.quality = static_cast<unsigned long>(in.integer(static_cast<size_t>(c_q)));
    rows[std::string(in.field(c_j))].push_back(r);
  }
  for (auto& [j, v] : rows) std::stable_sort(v.begin(), v.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
  return rows;
}

// Per-frame values of another file (the truth, the bound) joined by (t, joint).
void join(std::map<std::string, std::vector<Row>>& rows, const std::string& path, const char* a, const char* b,
          bool truth) {
  CsvReader in(path);
  const size_t c_t = in.require("t_s"), c_j = in.require("joint"), c_a = in.require(a);
  const long c_b = in.optional(b);
  std::map<std::pair<std::string, long long>, std::pair<double, double>> by;
  while (in.next()) by[{std::string(in.field(c_j)), key(in.number(c_t))}] = {in.number(c_a), optional_number(in, c_b)};
  for (auto& [j, v] : rows)
    for (Row& r : v) {
      auto it = by.find({j, key(r.t)});
      if (it == by.end()) continue;
      double* to = truth ? r.truth : r.bound;
      to[0] = it->second.first, to[1] = it->second.second;
    }
}

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

const char* kAngleName[2] = {"theta", "phi"};
const char* kAngleLabel[2] = {"θ", "φ"};

// Fig. 8: the estimate, its ±σ band, the truth, the flagged frames.
Figure trace(const std::string& joint, const std::vector<Row>& rows, int a) {
  Figure f(joint + "_" + kAngleName[a], joint + ": " + kAngleLabel[a] + " over time", "t (s)",
           std::string(kAngleLabel[a]) + " (deg)");
  std::string est, truth, flagged, restarted;
  bool any_truth = false, any_sigma = false;
  for (const Row& r : rows) {
    est += num(r.t) + " " + num(r.angle[a]) + " " + num(r.angle[a] - r.sigma[a]) + " " + num(r.angle[a] + r.sigma[a]) + "\n";
    if (!std::isnan(r.truth[a])) truth += num(r.t) + " " + num(r.truth[a]) + "\n", any_truth = true;
    any_sigma |= !std::isnan(r.sigma[a]);
    if (r.quality & kDoubtful) flagged += num(r.t) + " " + num(r.angle[a]) + "\n";
    if (r.quality & tracking::kQualityRestarted) restarted += num(r.t) + " " + num(r.angle[a]) + "\n";
  }
  f.data = {est};
  f.extra = "set style fill transparent solid 0.25 noborder";
  if (any_sigma) f.plots.push_back("$data0 using 1:3:4 with filledcurves lc rgb '#4c72b0' title '±σ'");
  f.plots.push_back("$data0 using 1:2 with lines lw 1.2 lc rgb '#1f3b73' title '" + std::string(kAngleLabel[a]) + " estimate'");
  auto add = [&](const std::string& block, const std::string& how) {
    if (block.empty()) return;
    f.data.push_back(block);
    f.plots.push_back("$data" + std::to_string(f.data.size() - 1) + " using 1:2 " + how);
  };
  if (any_truth) add(truth, "with lines lw 1 lc rgb '#c44e52' title 'truth'");
  add(flagged, "with points pt 7 ps 0.6 lc rgb '#dd8452' title 'flagged'");
  add(restarted, "with points pt 6 ps 0.8 lc rgb '#55a868' title 'restarted'");
  return f;
}

// Fig. 9: the error against the true angle.
Figure error_vs_angle(const std::string& joint, const std::vector<Row>& rows, int angles) {
  Figure f(joint + "_error_vs_angle", joint + ": error against the true θ", "true θ (deg)", "error (deg)");
  for (int a = 0; a < angles; ++a) {
    std::string d;
    for (const Row& r : rows)
      if (!std::isnan(r.truth[a])) d += num(r.truth[0]) + " " + num(r.error(a)) + "\n";
    f.data.push_back(d);
    f.plots.push_back("$data" + std::to_string(a) + " using 1:2 with points pt 7 ps 0.3 title '" + kAngleLabel[a] + " error'");
  }
  return f;
}

Figure histogram(const std::string& joint, const std::vector<Row>& rows, int angles) {
  Figure f(joint + "_error_histogram", joint + ": error histogram", "error (deg)", "frames");
  f.extra = "set style fill solid 0.5 border -1";
  for (int a = 0; a < angles; ++a) {
    std::vector<double> e;
    for (const Row& r : rows)
      if (!std::isnan(r.truth[a]) && std::isfinite(r.error(a))) e.push_back(r.error(a));
    if (e.empty()) continue;
    const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
    constexpr int kBins = 40;
    const double width = std::max((*hi - *lo) / kBins, 1e-6);
    std::vector<long> n(kBins + 1, 0);
    for (double x : e) ++n[static_cast<size_t>(std::floor((x - *lo) / width))];
    std::string d;
    for (int b = 0; b <= kBins; ++b) d += num(*lo + (b + 0.5) * width) + " " + std::to_string(n[static_cast<size_t>(b)]) + " " + num(width) + "\n";
    f.data.push_back(d);
    f.plots.push_back("$data" + std::to_string(f.data.size() - 1) + " using 1:2:3 with boxes title '" + kAngleLabel[a] + "'");
  }
  return f;
}

// The RMS error in windows over the session, with the bound's RMS beside it.
struct Window {
  double t = 0, rmse[2] = {kNaN, kNaN}, bound[2] = {kNaN, kNaN};
};

std::vector<Window> windows(const std::vector<Row>& rows, double window_s, int angles) {
  std::vector<Window> out;
  if (rows.empty()) return out;
  const double t0 = rows.front().t;
  std::map<long, std::vector<const Row*>> by;
  for (const Row& r : rows) by[static_cast<long>(std::floor((r.t - t0) / window_s))].push_back(&r);
  for (const auto& [w, rs] : by) {
    Window x;
    x.t = t0 + (static_cast<double>(w) + 0.5) * window_s;
    for (int a = 0; a < angles; ++a) {
      double se = 0, sb = 0;
      long ne = 0, nb = 0;
      for (const Row* r : rs) {
        if (!std::isnan(r->truth[a])) se += r->error(a) * r->error(a), ++ne;
        if (!std::isnan(r->bound[a])) sb += r->bound[a] * r->bound[a], ++nb;
      }
      if (ne) x.rmse[a] = std::sqrt(se / static_cast<double>(ne));
      if (nb) x.bound[a] = std::sqrt(sb / static_cast<double>(nb));
    }
    out.push_back(x);
  }
  return out;
}

Figure drift(const std::string& joint, const std::vector<Window>& w, int angles, double window_s) {
  Figure f(joint + "_error_windows", joint + ": RMS error in " + num(window_s) + " s windows", "t (s)", "RMSE (deg)");
  f.extra = "set yrange [0:*]";
  std::string d;
  for (const Window& x : w) d += num(x.t) + " " + num(x.rmse[0]) + " " + num(x.rmse[1]) + "\n";
  f.data = {d};
  for (int a = 0; a < angles; ++a)
    f.plots.push_back("$data0 using 1:" + std::to_string(2 + a) + " with linespoints pt 7 ps 0.5 title '" + kAngleLabel[a] + "'");
  return f;
}

Figure bound(const std::string& joint, const std::vector<Row>& rows, const std::vector<Window>& w, int angles) {
  Figure f(joint + "_bound", joint + ": Cramér-Rao bound and the error reached", "t (s)", "deg");
  f.extra = "set yrange [0:*]";
  std::string b, e;
  for (const Row& r : rows) b += num(r.t) + " " + num(r.bound[0]) + " " + num(r.bound[1]) + "\n";
  for (const Window& x : w)
    e += num(x.t) + " " + num(x.rmse[0]) + " " + num(x.rmse[1]) + " " + num(x.bound[0]) + " " + num(x.bound[1]) + "\n";
  f.data = {b, e};
  const char* colour[2] = {"'#4c72b0'", "'#dd8452'"};
  for (int a = 0; a < angles; ++a) {
    const std::string c = std::to_string(2 + a), lc = std::string(" lc rgb ") + colour[a];
    f.plots.push_back("$data0 using 1:" + c + " with lines lw 0.6" + lc + " title 'bound σ" + kAngleLabel[a] + " per frame'");
    f.plots.push_back("$data1 using 1:" + std::to_string(4 + a) + " with linespoints dt 2 pt 6 ps 0.6" + lc +
                      " title 'bound, RMS in windows'");
    f.plots.push_back("$data1 using 1:" + c + " with linespoints lw 2 pt 7 ps 0.6" + lc + " title 'RMSE " + kAngleLabel[a] +
                      ", in windows'");
  }
  return f;
}

}  // namespace

std::vector<std::string> plot_accuracy(const PlotOptions& o, const std::function<void(double)>& progress) {
  auto rows = read_rows(o.angles);
  if (rows.empty()) fail(o.angles, 0, "", "no joint angles in the file");
  if (!o.joint.empty()) {
    if (!rows.count(o.joint)) fail(o.angles, 0, "--joint", "no rows of joint '" + o.joint + "'");
    for (auto it = rows.begin(); it != rows.end();) it = it->first == o.joint ? std::next(it) : rows.erase(it);
  }
  if (!o.truth.empty()) join(rows, o.truth, "theta_deg", "phi_deg", true);
  if (!o.crlb.empty()) join(rows, o.crlb, "sigma_theta_deg", "sigma_phi_deg", false);
  std::vector<Figure> figures;
  for (const auto& [joint, v] : rows) {
    const int angles = v.front().dof2 ? 2 : 1;
    for (int a = 0; a < angles; ++a) figures.push_back(trace(joint, v, a));
    const double span = v.back().t - v.front().t;
    const double window = o.window_s > 0 ? o.window_s : std::max(1.0, span / 20.0);
    const auto w = windows(v, window, angles);
    if (!o.truth.empty()) {
      if (std::none_of(v.begin(), v.end(), [](const Row& r) { return !std::isnan(r.truth[0]); }))
        fail(o.truth, 0, "t_s", "no truth row at the times of joint '" + joint + "'s angles");
      figures.push_back(error_vs_angle(joint, v, angles));
      figures.push_back(histogram(joint, v, angles));
      figures.push_back(drift(joint, w, angles, window));
    }
    if (!o.crlb.empty()) figures.push_back(bound(joint, v, w, angles));
  }
  std::vector<std::string> files;
  for (size_t i = 0; i < figures.size(); ++i) {
    for (auto& f : draw({figures[i]}, o.out_dir)) files.push_back(f);
    if (progress) progress(static_cast<double>(i + 1) / static_cast<double>(figures.size()));
  }
  return files;
}

}  // namespace magdot::plot
