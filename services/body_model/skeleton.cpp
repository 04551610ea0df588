#include "body_model/skeleton.h"

#include <cmath>

#include "common/error.h"

namespace magdot::body_model {

Skeleton::Skeleton(const Rig& rig, std::map<std::string, JointGeometry> geometry)
    : rig_(rig), body_(build_body(rig, geometry)) {
  for (const auto& j : rig.joints) {
    joint_ids_.push_back(j.id);
    readings_[j.id] = std::nullopt;
  }
}

bool Skeleton::update(const std::string& joint, const JointReading& r) {
  auto it = readings_.find(joint);
  if (it == readings_.end()) fail(rig_.source, 0, "joint", "unknown joint '" + joint + "'");
  const Joint& j = *rig_.find_joint(joint);
  if (!std::isfinite(r.angles.theta_deg) || (j.dof == 2 && !std::isfinite(r.angles.phi_deg)) || !std::isfinite(r.t_s))
    fail(rig_.source, 0, "joint", "joint '" + joint + "': angles or time not finite");
  if (it->second && it->second->t_s > r.t_s) return false;
  JointReading v = r;
  if (j.dof == 1) v.angles.phi_deg = 0.0;
  it->second = v;
  latest_ = latest_ ? std::max(*latest_, r.t_s) : r.t_s;
  return true;
}

std::vector<SegmentPose> Skeleton::segments() const {
  std::map<std::string, JointState> states;
  for (const auto& [id, r] : readings_) states[id] = r ? r->angles : JointState{};
  std::map<std::string, Pose> poses;
  body_.unit_poses(rig_, Pose{}, states, {}, &poses);
  std::vector<SegmentPose> out;
  for (const auto& s : body_.segments) out.push_back({s.id, poses.at(s.id)});
  return out;
}

const std::optional<JointReading>& Skeleton::reading(const std::string& joint) const {
  const auto it = readings_.find(joint);
  if (it == readings_.end()) fail(rig_.source, 0, "joint", "unknown joint '" + joint + "'");
  return it->second;
}

size_t Skeleton::updated_since(double t_s) const {
  size_t n = 0;
  for (const auto& [id, r] : readings_) n += r && r->t_s > t_s;
  return n;
}

void Skeleton::restart() {
  for (auto& [joint, r] : readings_) r.reset();
  latest_.reset();
}

}  // namespace magdot::body_model
