#pragma once
// The tracker's options on the command line, mapped onto the tracking
// library's enums: read the same way by `magdot replay`/`localize` and by
// the tracking service, so that both run the same tracker.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "tracking/joint_tracker.h"
#include "tracking/localizer.h"
#include "tracking/motion_filter.h"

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
  if (method)
    add_choice<bool>(cmd, "--model", l.joint_model, {{"joint", true}, {"free", false}},
                     "Pose model of the joint solve: joint (the joint's kinematics from `magdot calibrate joint`, "
                     "where the calibration holds them; default) or free (a free relative pose every frame)");
  add_choice<Moment>(cmd, "--moment", l.moment, {{"fixed", Moment::kFixed}, {"free", Moment::kFree}},
                     "Magnet moment: fixed to the rig's value, or free (paper)");
  add_choice<FieldModel>(cmd, "--magnet-model", l.field,
                         {{"octupole", FieldModel::kOctupole}, {"dipole", FieldModel::kDipole}},
                         "Field model of the magnets: dipole (paper, default) or octupole (dipole and the octupole "
                         "of the rig's cylinder)");
}

// --smooth and --motion-noise into `o`. `offline`: full allowed (the whole
// recording at hand); `auto_noise`: a motion noise of "auto", the default
// (estimated per joint from the recording).
inline void add_smoothing_options(CLI::App* cmd, tracking::SmoothingOptions& o, bool offline, bool auto_noise) {
  const std::string modes = offline ? "none|causal|lag:SECONDS|full" : "none|causal|lag:SECONDS";
  cmd->add_option_function<std::string>(
         "--smooth",
         [&o](const std::string& v) {
           const auto p = tracking::parse_smoothing("--smooth", v);
           o.mode = p.mode;
           o.lag_s = p.lag_s;
         },
         "Motion filter of each joint's angles: none (per-frame estimates, default), causal (Kalman filter, no "
         "latency), lag:SECONDS (fixed-lag smoother, that much latency)" +
             std::string(offline ? " or full (smoother over the whole recording)" : "") +
             "; sigma becomes the filter's posterior")
      ->type_name(modes)
      ->check(CLI::Validator(
          [offline](std::string& v) {
            try {
              const auto p = tracking::parse_smoothing("--smooth", v);
              if (!offline && p.mode == tracking::Smoothing::kFull) return std::string("full needs the whole recording: offline only");
              return std::string();
            } catch (const std::exception& e) {
              return std::string(e.what());
            }
          },
          modes));
  char def[32];
  std::snprintf(def, sizeof def, "%g", tracking::kHumanMotionNoise);
  if (auto_noise) o.motion_noise = 0.0;
  // Q, or offline Q1,Q2,... one per window of --motion-noise-window.
  auto parse_noise = [](const std::string& v, std::vector<double>& qs) {
    qs.clear();
    size_t at = 0;
    while (true) {
      const size_t comma = v.find(',', at);
      const std::string one = v.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      char* end = nullptr;
      const double q = std::strtod(one.c_str(), &end);
      if (one.empty() || *end != '\0' || !std::isfinite(q) || !(q > 0)) return false;
      qs.push_back(q);
      if (comma == std::string::npos) return true;
      at = comma + 1;
    }
  };
  cmd->add_option_function<std::string>(
         "--motion-noise",
         [&o, parse_noise](const std::string& v) {
           std::vector<double> qs;
           if (v == "auto" || !parse_noise(v, qs)) {
             o.motion_noise = 0.0;
             return;
           }
           o.motion_noise = qs.front();
           if (qs.size() > 1) o.motion_noise_schedule = qs;
         },
         std::string("The motion prior: power spectral density of the angular acceleration (deg^2/s^3); ") +
             (auto_noise ? "auto (default): each joint's maximum-likelihood value from the recording"
                      : std::string("default ") + def + ", sized for human motion") +
             (offline ? "; Q1,Q2,... one per window of --motion-noise-window" : ""))
      ->type_name(auto_noise ? "auto|Q" : "Q")
      ->check(CLI::Validator(
          [auto_noise, offline, parse_noise](std::string& v) {
            if (auto_noise && v == "auto") return std::string();
            std::vector<double> qs;
            if (parse_noise(v, qs) && (offline || qs.size() == 1)) return std::string();
            return std::string("must be a number > 0") + (offline ? ", a list of them (Q1,Q2,...)" : "") +
                   (auto_noise ? " or auto" : "");
          },
          "Q"));
  if (!offline) return;
  cmd->add_option("--motion-noise-window", o.motion_noise_window_s,
                  "The motion noise in windows of this many seconds of frame time, one value each (Q1,Q2,... or, "
                  "with auto, each window's maximum-likelihood value); default one for the whole recording")
      ->check(CLI::Range(1e-3, 86400.0));
}

}  // namespace magdot::cli
