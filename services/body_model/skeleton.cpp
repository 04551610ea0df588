#include "body_model/skeleton.h"

#include <cmath>

#include "common/error.h"

namespace magdot::body_model {

Skeleton::Skeleton(const Rig& rig, std::map<std::string, JointGeometry> geometry)
    : rig_(rig), body_(build_body(rig, geometry)) {
  for (const auto& j : rig.joints) {
    joint_ids_.push_back(j.id);
    readings_[j.id];
  }
}

bool Skeleton::update(const std::string& joint, const JointReading& r) {
  auto it = readings_.find(joint);
  if (it == readings_.end()) fail(rig_.source, 0, "joint", "unknown joint '" + joint + "'");
  const Joint& j = *rig_.find_joint(joint);
  if (!std::isfinite(r.angles.theta_deg) || (j.dof == 2 && !std::isfinite(r.angles.phi_deg)) || !std::isfinite(r.t_s))
    fail(rig_.source, 0, "joint", "joint '" + joint + "': angles or time not finite");
  auto& h = it->second;
  if (!h.empty() && h.back().t_s > r.t_s) return false;
  JointReading v = r;
  if (j.dof == 1) v.angles.phi_deg = 0.0;
  h.push_back(v);
  if (h.size() > kHistory) h.pop_front();
  latest_ = latest_ ? std::max(*latest_, r.t_s) : r.t_s;
  return true;
}

std::vector<SegmentPose> Skeleton::pose(const std::map<std::string, Angles>& states) const {
  std::map<std::string, Pose> poses;
  body_.unit_poses(rig_, Pose{}, states, {}, &poses);
  std::vector<SegmentPose> out;
  for (const auto& s : body_.segments) out.push_back({s.id, poses.at(s.id)});
  return out;
}

std::vector<SegmentPose> Skeleton::segments() const {
  std::map<std::string, Angles> states;
  for (const auto& id : joint_ids_) {
    const JointReading* r = reading(id);
    states[id] = r ? r->angles : Angles{};
  }
  return pose(states);
}

std::vector<SegmentPose> Skeleton::segments_at(double t_s) const {
  std::map<std::string, Angles> states;
  for (const auto& id : joint_ids_) {
    const JointReading* r = reading_at(id, t_s);
    states[id] = r ? r->angles : Angles{};
  }
  return pose(states);
}

const std::deque<JointReading>& Skeleton::history(const std::string& joint) const {
  const auto it = readings_.find(joint);
  if (it == readings_.end()) fail(rig_.source, 0, "joint", "unknown joint '" + joint + "'");
  return it->second;
}

const JointReading* Skeleton::reading(const std::string& joint) const {
  const auto& h = history(joint);
  return h.empty() ? nullptr : &h.back();
}

const JointReading* Skeleton::reading_at(const std::string& joint, double t_s) const {
  const JointReading* best = nullptr;
  for (const auto& r : history(joint))
    if (!best || std::abs(r.t_s - t_s) < std::abs(best->t_s - t_s)) best = &r;
  return best;
}

void Skeleton::restart() {
  for (auto& [joint, h] : readings_) h.clear();
  latest_.reset();
}

}  // namespace magdot::body_model
