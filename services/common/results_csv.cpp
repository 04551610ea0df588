#include "common/results_csv.h"

#include <algorithm>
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
  const long sth = r.optional("sigma_theta_deg"), sph = r.optional("sigma_phi_deg");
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
    for (auto [col, out] : {std::pair{sth, &a.sigma_theta_deg}, std::pair{sph, &a.sigma_phi_deg}}) {
      if (col < 0 || r.empty(static_cast<size_t>(col))) continue;
      *out = r.number(static_cast<size_t>(col));
      if (!(**out >= 0)) r.fail_field(static_cast<size_t>(col), "a sigma must be >= 0");
    }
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

std::vector<SkeletonFrameRows> read_skeleton(const std::string& path, const std::vector<std::string>* segments) {
  CsvReader in(path);
  const size_t c_t = in.require("t_s"), c_body = in.require("body"), c_seg = in.require("segment");
  const size_t c_x = in.require("x_mm"), c_y = in.require("y_mm"), c_z = in.require("z_mm");
  const size_t c_qw = in.require("qw"), c_qx = in.require("qx"), c_qy = in.require("qy"), c_qz = in.require("qz");
  std::vector<SkeletonFrameRows> frames;
  std::string body;
  auto complete = [&] {
    if (!segments || frames.empty()) return;
    const SkeletonFrameRows& f = frames.back();
    for (const auto& s : *segments)
      if (!f.segments.count(s))
        fail(path, f.line, "segment", "the frame at t_s " + std::to_string(f.t_s) + " has no segment '" + s + "'");
  };
  while (in.next()) {
    const double t = in.number(c_t);
    const std::string b(in.field(c_body)), seg(in.field(c_seg));
    if (body.empty()) body = b;
    if (b != body) in.fail_field(c_body, "a second body '" + b + "' (the file holds '" + body + "')");
    if (!frames.empty() && t < frames.back().t_s) in.fail_field(c_t, "time goes back");
    if (frames.empty() || t != frames.back().t_s) {
      complete();
      frames.push_back({t, in.line(), {}});
    }
    if (segments && std::find(segments->begin(), segments->end(), seg) == segments->end())
      in.fail_field(c_seg, "unknown segment '" + seg + "'");
    if (frames.back().segments.count(seg)) in.fail_field(c_seg, "a second row of segment '" + seg + "' at the same t_s");
    const Eigen::Quaterniond q(in.number(c_qw), in.number(c_qx), in.number(c_qy), in.number(c_qz));
    if (std::abs(q.norm() - 1.0) > 1e-3) in.fail_field(c_qw, "the quaternion is not of unit length");
    frames.back().segments[seg] = {q.normalized().toRotationMatrix(),
                                   Eigen::Vector3d(in.number(c_x), in.number(c_y), in.number(c_z))};
  }
  complete();
  return frames;
}

}  // namespace magdot
