// magdot place --rig RIG --motion SCENARIO --joint J: the placements of a
// joint's units with the least Cramér-Rao bound over the joint's motion
// (tracking/placement.h), beside the scenario's own placement.
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <tuple>

#include "acquisition/sim/scenario.h"
#include "common/error.h"
#include "tracking/placement.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

// The motion's angles, at most this many, evenly over its duration.
constexpr int kMotionSamples = 240;

std::pair<double, double> range(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  char* end = nullptr;
  const std::string a = text.substr(0, colon), b = colon == std::string::npos ? "" : text.substr(colon + 1);
  const double lo = std::strtod(a.c_str(), &end);
  const bool lo_ok = !a.empty() && *end == '\0';
  const double hi = std::strtod(b.c_str(), &end);
  const bool hi_ok = !b.empty() && *end == '\0';
  if (!lo_ok || !hi_ok || !(lo > 0) || !(hi >= lo) || !std::isfinite(hi))
    fail("", 0, option, "'" + text + "': expected LO:HI in mm, 0 < LO <= HI");
  return {lo, hi};
}

void print(const char* label, const tracking::PlacementBound& b, int dof, double given) {
  const auto& p = b.placement;
  if (dof == 2)
    std::printf("%-6s %7.1f %7.1f %9.0f %9.0f %10.3f %10.3f %9.2f %9.1f%s\n", label, p.D_mm, p.h_mm, p.theta0_deg,
                p.phi0_deg, b.rms_theta_deg, b.rms_phi_deg, b.score() / given, b.min_distance_mm,
                b.unobservable ? "  (unobservable frames)" : "");
  else
    std::printf("%-6s %7.1f %7.1f %9s %9s %10.3f %10s %9.2f %9.1f%s\n", label, p.D_mm, p.h_mm, "-", "-", b.rms_theta_deg,
                "-", b.score() / given, b.min_distance_mm, b.unobservable ? "  (unobservable frames)" : "");
}

}  // namespace

void add_place_verb(CLI::App& app) {
  struct Opts {
    std::string rig, motion, joint, d_mm = "30:60", h_mm = "15:40";
    double tilt_max_deg = 90.0, min_gap_mm = 30.0;
    int steps = 5, top = 5;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "place", "Search the placement of a joint's units (distance, offset, the distal unit's turn) for the least "
               "Cramer-Rao bound over a motion");
  cmd->add_option("--rig", o->rig, "Rig YAML file")->required();
  cmd->add_option("--motion", o->motion, "Scenario YAML file whose motion of the joint is to be tracked")->required();
  cmd->add_option("--joint", o->joint, "Joint id")->required();
  cmd->add_option("--d-mm", o->d_mm, "LO:HI, the distance between the units (SPEC §2's D; default 30:60)");
  cmd->add_option("--h-mm", o->h_mm, "LO:HI, the joint's offset from the units (SPEC §2's h; default 15:40)");
  cmd->add_option("--tilt-max-deg", o->tilt_max_deg,
                  "2-DoF joints: how far from the limb's axis the distal unit may be turned (default 90)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_option("--min-gap-mm", o->min_gap_mm, "The units' centres never nearer than this over the motion (default 30)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--steps", o->steps, "Grid points per length range (default 5)")->check(CLI::Range(1, 50));
  cmd->add_option("--top", o->top, "How many of the best placements to print (default 5)")->check(CLI::Range(1, 1000));
  cmd->callback([o] {
    const Rig rig = load_rig(o->rig);
    const Joint* j = rig.find_joint(o->joint);
    if (!j) fail(o->rig, 0, "--joint", "unknown joint '" + o->joint + "'");
    const sim::Scenario sc = sim::load_scenario(o->motion, rig);
    const auto m = sc.motions.find(j->id);
    if (m == sc.motions.end()) fail(o->motion, 0, "motions", "no motion of joint '" + j->id + "'");
    tracking::PlacementLimits lim;
    std::tie(lim.D_min_mm, lim.D_max_mm) = range(o->d_mm, "--d-mm");
    std::tie(lim.h_min_mm, lim.h_max_mm) = range(o->h_mm, "--h-mm");
    lim.theta0_max_deg = o->tilt_max_deg;
    lim.steps = o->steps;
    lim.min_gap_mm = o->min_gap_mm;
    std::vector<Angles> motion;
    const double duration = m->second.duration_s();
    for (int i = 0; i < kMotionSamples; ++i) motion.push_back(m->second.at(duration * i / (kMotionSamples - 1)));
    const JointGeometry& base = sc.geometry.at(j->id);
    const Unit &u1 = *rig.find_unit(j->proximal), &u2 = *rig.find_unit(j->distal);
    const SensorModel model;
    // The scenario's own placement: its D and h, and where its limb axis points at rest.
    tracking::Placement given{base.D_mm, base.h_mm};
    if (j->dof == 2) {
      const Eigen::Vector3d v0 = rot_z(180.0) * base.limb_axis;
      given.theta0_deg = angle_between_deg(v0, Eigen::Vector3d::UnitZ());
      given.phi0_deg = rad2deg(std::atan2(v0.y(), v0.x()));
    }
    const auto now = tracking::placement_bound(u1, u2, *j, base, given, motion, model);
    const auto best = tracking::search_placements(u1, u2, *j, base, motion, model, lim);
    std::printf("%s over %s (%d angles): the bound of each placement, RMS over the motion (deg)\n", j->id.c_str(),
                o->motion.c_str(), kMotionSamples);
    std::printf("%-6s %7s %7s %9s %9s %10s %10s %9s %9s\n", "", "D_mm", "h_mm", "theta0", "phi0", "theta", "phi",
                "x_given", "gap_mm");
    print("given", now, j->dof, now.score());
    for (int i = 0; i < o->top && i < static_cast<int>(best.size()); ++i)
      print(("#" + std::to_string(i + 1)).c_str(), best[static_cast<size_t>(i)], j->dof, now.score());
  });
}

}  // namespace magdot::cli
