// magdot crlb --rig RIG --scenario S [--model M] [--smooth F] [--skip S] [--out FILE]:
// the Cramér-Rao bound of every joint's angles along a scenario, for what
// the estimator knows of the joint (tracking/crlb.h); with a motion filter,
// the Bayesian bound of its motion prior (tracking/motion_filter.h).
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>

#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "common/csv.h"
#include "common/error.h"
#include "cli/tracker_options.h"
#include "tracking/crlb.h"
#include "tracking/motion_filter.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

struct Summary {
  long n = 0;
  double sum2_theta = 0, sum2_phi = 0, worst_theta = 0, worst_phi = 0;
  long unobservable = 0;
  void add(double sigma_theta, double sigma_phi) {
    ++n;
    sum2_theta += sigma_theta * sigma_theta;
    sum2_phi += sigma_phi * sigma_phi;
    worst_theta = std::max(worst_theta, sigma_theta);
    worst_phi = std::max(worst_phi, sigma_phi);
  }
};

class BoundSink : public sim::SimulationSink {
 public:
  explicit BoundSink(std::function<void(const sim::TruthRelative&)> f) : f_(std::move(f)) {}
  void frame(const UnitFrame&) override {}
  void relative(const sim::TruthRelative& r) override { f_(r); }

 private:
  std::function<void(const sim::TruthRelative&)> f_;
};

}  // namespace

void add_crlb_verb(CLI::App& app) {
  struct Opts {
    std::string rig, scenario, out, model = "free";
    double skip_s = 0.0;
    tracking::SmoothingOptions smoothing;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("crlb", "Cramer-Rao lower bound of every joint's angles along a scenario");
  cmd->add_option("--rig", o->rig, "Rig YAML file")->required();
  cmd->add_option("--scenario", o->scenario, "Scenario YAML file")->required();
  cmd->add_option("--out", o->out, "Write the bound per frame: t_s,joint,sigma_theta_deg,sigma_phi_deg");
  cmd->add_option("--model", o->model,
                  "free: a free relative pose and a background per unit (the per-frame solve, default); "
                  "joint: the joint's kinematics known (a hinge's axis, a ball's centre: its twist stays unknown); "
                  "joint+field: also one uniform field for both units")
      ->check(CLI::IsMember({"free", "joint", "joint+field"}));
  cli::add_smoothing_options(cmd, o->smoothing, true, false);
  cmd->add_option("--skip", o->skip_s,
                  "Leave the frames before this time out of the summary, as eval --skip does (s; the filters still "
                  "run from the start, and --out keeps every frame)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    const Rig rig = load_rig(o->rig);
    sim::Scenario sc = sim::load_scenario(o->scenario, rig);
    const SensorModel model;
    const tracking::BoundModel bound_model = o->model == "free"    ? tracking::BoundModel::kFree
                                             : o->model == "joint" ? tracking::BoundModel::kJoint
                                                                   : tracking::BoundModel::kJointField;
    std::unique_ptr<CsvWriter> out;
    if (!o->out.empty())
      out = std::make_unique<CsvWriter>(o->out, std::vector<std::string>{"t_s", "joint", "sigma_theta_deg", "sigma_phi_deg"});
    std::map<std::string, Summary> sums;
    auto record = [&](const Joint& j, double t_s, double sigma_theta, double sigma_phi) {
      if (t_s >= o->skip_s) sums[j.id].add(sigma_theta, sigma_phi);
      if (!out) return;
      out->num(t_s, 6).str(j.id).num(sigma_theta, 6);
      if (j.dof == 2) out->num(sigma_phi, 6); else out->blank();
      out->end_row();
    };
    // Per joint, its filter, fed each frame's bound as the σ of a
    // measurement (the posterior's σ does not depend on the values).
    std::map<std::string, std::unique_ptr<tracking::JointSmoother>> filters;
    if (o->smoothing.mode != tracking::Smoothing::kNone)
      for (const auto& j : rig.joints)
        filters[j.id] = std::make_unique<tracking::JointSmoother>(
            j.dof, o->smoothing, [&record, &j](double t, const tracking::JointEstimate& e) {
              record(j, t, e.sigma.sigma_theta_deg, e.sigma.sigma_phi_deg);
            });
    // Each frame's bound as the simulator makes the frame: without a
    // smoother, memory does not grow with the scenario's length.
    BoundSink sink([&](const sim::TruthRelative& r) {
      const Joint& j = *rig.find_joint(r.joint);
      const auto b = tracking::joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j, r.s2_in_s1,
                                                model, bound_model, {&sc.geometry.at(j.id), r.angles, r.uniform_s1_uT});
      if (!b.observable) {
        ++sums[j.id].unobservable;
        return;
      }
      if (filters.empty()) return record(j, r.t_s, b.sigma_theta_deg, b.sigma_phi_deg);
      tracking::JointEstimate e;
      e.sigma = b;
      filters.at(j.id)->push(r.t_s, e);
    });
    sim::Simulator(rig, sc).run_session(sink);
    for (auto& [id, f] : filters) f->finish();
    if (out) out->close();
    std::printf("%-14s %7s %14s %14s %14s %14s\n", "joint", "frames", "rms_theta_deg", "max_theta_deg",
                "rms_phi_deg", "max_phi_deg");
    for (const auto& j : rig.joints) {
      const Summary& s = sums[j.id];
      const double n = std::max<long>(1, s.n);
      if (j.dof == 2)
        std::printf("%-14s %7ld %14.4f %14.4f %14.4f %14.4f\n", j.id.c_str(), s.n, std::sqrt(s.sum2_theta / n),
                    s.worst_theta, std::sqrt(s.sum2_phi / n), s.worst_phi);
      else
        std::printf("%-14s %7ld %14.4f %14.4f %14s %14s\n", j.id.c_str(), s.n, std::sqrt(s.sum2_theta / n),
                    s.worst_theta, "-", "-");
      if (s.unobservable) std::printf("  %s: %ld frame(s) where the angles are not observable\n", j.id.c_str(), s.unobservable);
    }
  });
}

}  // namespace magdot::cli
