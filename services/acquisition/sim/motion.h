#pragma once
// Joint motions of a scenario: a joint's angles (θ, and φ for 2-DoF joints)
// as functions of time, built from a list of segments played in order.
#include <memory>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "common/kinematics.h"
#include "common/rig.h"

namespace magdot::sim {

class MotionSegment {
 public:
  virtual ~MotionSegment() = default;
  virtual double duration_s() const = 0;
  // `t` runs from 0 to duration_s(); `start` is where the previous segment ended.
  virtual Angles at(double t, const Angles& start) const = 0;
};

class JointMotion {
 public:
  JointMotion() = default;
  explicit JointMotion(std::vector<std::shared_ptr<MotionSegment>> segments, Angles initial)
      : segments_(std::move(segments)), initial_(initial) {}
  Angles at(double t_s) const;  // holds the last state after the end
  double duration_s() const;

 private:
  std::vector<std::shared_ptr<MotionSegment>> segments_;
  Angles initial_;
};

// Parses the list under motions.<joint> ("sweep", "hold", "random", "gait",
// "raise"); `seed` makes "random" reproducible. Errors name the key.
JointMotion parse_motion(const YamlContext& y, const YAML::Node& list, const std::string& key,
                         int dof, unsigned long seed);

// Knee flexion over one gait cycle (0..1) for "walk", "jog" or "run".
double knee_gait_deg(const std::string& style, double phase);

}  // namespace magdot::sim
