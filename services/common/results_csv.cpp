#include "common/results_csv.h"

#include <cmath>
#include <map>

#include "common/csv.h"
#include "common/rig.h"

namespace magdot {
namespace {

// Angles are read in degrees; beyond a turn either way a value is not one.
constexpr double kMaxAngle_deg = 360.0;

}  // namespace

std::vector<AngleRow> read_angles(const std::string& path) {
  CsvReader r(path);
  const size_t t = r.require("t_s"), j = r.require("joint"), th = r.require("theta_deg"),
               ph = r.require("phi_deg");
  std::vector<AngleRow> rows;
  std::map<std::string, double> last_t;  // per joint: rows come in time order, once each
  auto angle = [&](size_t i) {
    const double v = r.number(i);
    if (std::abs(v) > kMaxAngle_deg) r.fail_field(i, "not an angle in degrees: " + std::string(r.field(i)));
    return v;
  };
  while (r.next()) {
    AngleRow a{r.number(t), std::string(r.field(j)), angle(th), std::nullopt, r.line()};
    if (!valid_id(a.joint)) r.fail_field(j, "'" + a.joint + "' is not a joint id");
    if (!r.empty(ph)) a.phi_deg = angle(ph);
    const auto [it, fresh] = last_t.try_emplace(a.joint, a.t_s);
    if (!fresh) {
      if (a.t_s == it->second) r.fail_field(t, "a second row of joint " + a.joint + " at " + std::string(r.field(t)));
      if (a.t_s < it->second) r.fail_field(t, "joint " + a.joint + "'s time goes back to " + std::string(r.field(t)));
      it->second = a.t_s;
    }
    rows.push_back(std::move(a));
  }
  return rows;
}

std::vector<PoseRow> read_poses(const std::string& path) {
  CsvReader r(path);
  const size_t t = r.require("t_s"), o = r.require("observer"), g = r.require("target");
  const size_t c[6] = {r.require("x_mm"), r.require("y_mm"), r.require("z_mm"),
                       r.require("mx"),   r.require("my"),   r.require("mz")};
  std::vector<PoseRow> rows;
  while (r.next()) {
    PoseRow p{r.number(t), std::string(r.field(o)), std::string(r.field(g)), {}, {}, r.line()};
    for (int i = 0; i < 3; ++i) {
      p.position_mm[i] = r.number(c[i]);
      p.moment_dir[i] = r.number(c[i + 3]);
    }
    rows.push_back(std::move(p));
  }
  return rows;
}

AnglesCsvWriter::AnglesCsvWriter(const std::string& path)
    : out_(path, {"t_s", "joint", "theta_deg", "phi_deg", "sigma_theta_deg", "sigma_phi_deg", "quality",
                  "chi2_per_dof", "field_mismatch_uT"}) {}

void AnglesCsvWriter::row(double t_s, const std::string& joint, int dof, double theta_deg, double phi_deg,
                          double sigma_theta_deg, double sigma_phi_deg, unsigned long quality, double chi2_per_dof,
                          double field_mismatch_uT) {
  auto put = [&](double v, int decimals) {
    if (std::isfinite(v)) out_.num(v, decimals); else out_.blank();
  };
  out_.num(t_s, 6).str(joint);
  put(theta_deg, 4);
  put(dof == 2 ? phi_deg : NAN, 4);
  put(sigma_theta_deg, 4);
  put(dof == 2 ? sigma_phi_deg : NAN, 4);
  out_.integer(static_cast<long>(quality));
  put(chi2_per_dof, 3);
  put(field_mismatch_uT, 3);
  out_.end_row();
}

}  // namespace magdot
