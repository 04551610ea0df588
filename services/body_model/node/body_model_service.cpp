#include "body_model/node/body_model_service.h"

#include <cmath>

#include <Eigen/Geometry>

#include "common/error.h"
#include "common/limits.h"
#include "dds/convert.h"

namespace magdot::body_model {
namespace {

std::string body_id_for(const Rig& rig, const std::string& given) {
  const std::string id = given.empty() ? dds::rig_name(rig) : given;
  if (id.size() > limits::kMaxIdLength)
    fail("", 0, "--body", "longer than " + std::to_string(limits::kMaxIdLength) + " characters");
  return id;
}

}  // namespace

BodyModelService::BodyModelService(const Rig& rig, const BodyModelOptions& o, int domain)
    : rig_(rig),
      o_{body_id_for(rig, o.body_id), o.max_wait_s},
      skeleton_(rig),
      cadence_(skeleton_.joints(), o_.max_wait_s),
      node_("magdot-body-model", domain),
      status_(node_, "body_model"),
      out_(node_, dds::kSkeletonTopic),
      in_(node_, dds::kJointAnglesTopic) {
  c_.published_balances = false;  // skeletons, not one per reading: readings end as consumed
}

void BodyModelService::publish(const Beat& b) {
  msg::Skeleton s;
  s.body(o_.body_id);
  s.session(b.session);
  s.seq(b.seq);
  s.stamp_ns(dds::to_stamp_ns(b.t_s));
  for (const auto& p : skeleton_.segments_at(b.t_s)) {
    msg::SegmentPose m;
    m.segment(p.segment);
    const Eigen::Quaterniond q(p.world.R);
    for (int i = 0; i < 3; ++i) m.position_mm()[i] = p.world.t[i];
    m.orientation_wxyz() = {q.w(), q.x(), q.y(), q.z()};
    s.segments().push_back(m);
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (const auto& id : skeleton_.joints()) {
    const Joint& j = *rig_.find_joint(id);
    msg::JointAngles a;
    a.joint(id);
    a.dof(static_cast<uint8_t>(j.dof));
    const JointReading* r = skeleton_.reading_at(id, b.t_s);
    a.stamp_ns(r ? dds::to_stamp_ns(r->t_s) : 0);
    a.theta_deg(r ? r->angles.theta_deg : kNaN);
    a.phi_deg(r && j.dof == 2 ? r->angles.phi_deg : kNaN);
    a.sigma_theta_deg(r ? r->sigma_theta_deg : kNaN);
    a.sigma_phi_deg(r && j.dof == 2 ? r->sigma_phi_deg : kNaN);
    a.quality(r ? r->quality : 0);
    a.session(r ? r->session : 0);
    a.seq(r ? r->seq : 0);
    s.joints().push_back(a);
  }
  if (out_.write(s))
    ++c_.published;
  else
    ++unsent_;
}

void BodyModelService::handle(const msg::JointAngles& m) {
  try {
    const std::string joint = m.joint().to_string();
    if (!rig_.find_joint(joint)) fail(dds::kJointAnglesTopic, 0, "joint", "unknown joint '" + joint + "'");
    if (!gaps_.feed(joint, m.session(), m.seq()))
      fail(dds::kJointAnglesTopic, 0, "seq", "joint " + joint + ": sequence number " + std::to_string(m.seq()) +
                                                 " jumps further than its unit could have sent");
    // A new session (the source restarted): times start afresh.
    auto [it, fresh] = session_.try_emplace(joint, m.session());
    if (!fresh && it->second != m.session()) {
      skeleton_.restart();
      cadence_.restart();
      for (auto& [j, s] : session_) s = m.session();
    }
    JointReading r;
    r.t_s = dds::to_seconds(m.stamp_ns());
    r.angles = {m.theta_deg(), m.phi_deg()};
    r.sigma_theta_deg = m.sigma_theta_deg();
    r.sigma_phi_deg = m.sigma_phi_deg();
    r.quality = m.quality();
    r.session = m.session();
    r.seq = m.seq();
    if (!skeleton_.update(joint, r)) {
      ++c_.dropped_by["stale"];  // older than what the joint holds
      return;
    }
    ++c_.consumed;
    c_.stream_stamp_ns = std::max(c_.stream_stamp_ns, m.stamp_ns());
    cadence_.reading(joint, r.t_s, r.session, r.seq, std::chrono::steady_clock::now());
  } catch (const Error& e) {
    c_.refuse("magdot-body-model", e.key(), e.what());
  }
}

void BodyModelService::sync() {
  dds::count_input(c_, in_, gaps_, "no angle");
}

void BodyModelService::step(std::chrono::milliseconds timeout) {
  // Short waits: a skeleton that waited max_wait must go out without new input.
  const auto m = in_.pop(std::min(timeout, std::chrono::milliseconds(20)));
  if (m) handle(*m);
  while (const auto b = cadence_.due(std::chrono::steady_clock::now())) publish(*b);
  sync();
  status_.tick(c_);
}

void BodyModelService::stop(std::chrono::milliseconds deadline) {
  // What a stop left in the queue was received, and is dropped.
  c_.dropped_by["at stop"] = in_.detach();
  c_.unacknowledged = static_cast<dds::Count>(out_.close(deadline));
  sync();
  dds::count_latency(c_, in_);
  if (unsent_ > 0) std::fprintf(stderr, "magdot-body-model: %llu skeletons not sent\n", unsent_);
  status_.final(c_);
}

}  // namespace magdot::body_model
