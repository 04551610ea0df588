#pragma once
// The tracker's options on the command line, mapped onto the tracking
// library's enums: read the same way by `magdot replay`/`localize` and by
// the tracking service, so that both run the same tracker.
#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tracking/joint_tracker.h"
#include "tracking/localizer.h"

namespace magdot::cli {

// An option taking one of `choices`' names, setting `target` to its value.
template <typename E>
CLI::Option* add_choice(CLI::App* cmd, const std::string& name, E& target,
                        const std::vector<std::pair<std::string, E>>& choices, const std::string& help) {
  std::vector<std::string> names;
  for (const auto& c : choices) names.push_back(c.first);
  return cmd
      ->add_option_function<std::string>(
          name,
          [&target, choices](const std::string& v) {
            for (const auto& c : choices)
              if (c.first == v) target = c.second;
          },
          help)
      ->check(CLI::IsMember(names));
}

// --moment and --magnet-model into `l`; with `method` given, --method too.
inline void add_tracker_options(CLI::App* cmd, tracking::LocalizerOptions& l, tracking::Method* method = nullptr) {
  using tracking::FieldModel;
  using tracking::Method;
  using tracking::Moment;
  if (method)
    add_choice<Method>(cmd, "--method", *method, {{"joint", Method::kJoint}, {"paper", Method::kPaper}},
                       "Angle estimator: joint (one solve of the relative pose from all sensors, default) or paper "
                       "(each unit localises the partner's magnet, Eq. 1-10)");
  add_choice<Moment>(cmd, "--moment", l.moment, {{"fixed", Moment::kFixed}, {"free", Moment::kFree}},
                     "Magnet moment: fixed to the rig's value, or free (paper)");
  add_choice<FieldModel>(cmd, "--magnet-model", l.field,
                         {{"octupole", FieldModel::kOctupole}, {"dipole", FieldModel::kDipole}},
                         "Field model of the magnets: dipole (paper, default) or octupole (dipole and the octupole "
                         "of the rig's cylinder)");
}

}  // namespace magdot::cli
