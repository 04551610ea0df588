#pragma once
// The tracker's options, read the same way by `magdot replay`/`localize`
// and by the tracking service, so that both run the same tracker.
#include <CLI/CLI.hpp>
#include <string>

#include "tracking/joint_tracker.h"
#include "tracking/localizer.h"

namespace magdot::pipeline {

struct TrackerOptions {
  std::string method = "joint";        // joint (default) or paper
  std::string moment = "fixed";        // fixed to the rig's value, or free (paper)
  std::string magnet_model = "dipole";  // dipole (paper) or octupole

  tracking::Method tracking_method() const {
    return method == "paper" ? tracking::Method::kPaper : tracking::Method::kJoint;
  }
  tracking::LocalizerOptions localizer() const {
    tracking::LocalizerOptions l;
    l.fixed_moment = moment == "fixed";
    l.octupole = magnet_model == "octupole";
    return l;
  }
};

// --moment and --magnet-model; with `with_method`, --method too.
inline void add_tracker_options(CLI::App* cmd, TrackerOptions& o, bool with_method) {
  if (with_method)
    cmd->add_option("--method", o.method,
                    "Angle estimator: joint (one solve of the relative pose from all sensors, default) or paper "
                    "(each unit localises the partner's magnet, Eq. 1-10)")
        ->check(CLI::IsMember({"joint", "paper"}));
  cmd->add_option("--moment", o.moment, "Magnet moment: fixed to the rig's value, or free (paper)")
      ->check(CLI::IsMember({"fixed", "free"}));
  cmd->add_option("--magnet-model", o.magnet_model,
                  "Field model of the magnets: dipole (paper, default) or octupole (dipole and the octupole of the "
                  "rig's cylinder)")
      ->check(CLI::IsMember({"octupole", "dipole"}));
}

}  // namespace magdot::pipeline
