#include "tracking/node/tracking_service.h"

#include <cstdio>

#include "common/error.h"
#include "dds/convert.h"
#include "tracking/node/tracking_msgs.h"

namespace magdot::tracking {
namespace {

// Frames the time-order buffer holds at most before it releases the
// earliest regardless.
constexpr size_t kMaxHeld = 4096;
// Without frames for this long, the stream paused or a unit went quiet:
// what waits is solved so its estimates go out now.
constexpr std::chrono::milliseconds kIdleFlush{500};

}  // namespace

TrackingService::TrackingService(const Rig& rig, const TrackingServiceOptions& o, int domain)
    : rig_(rig),
      o_(o),
      node_("magdot-tracking", domain),
      status_(node_, "tracking"),
      angles_out_(node_, dds::kJointAnglesTopic),
      poses_out_(node_, dds::kMagnetPoseTopic),
      cal_in_(node_, dds::kCalibrationTopic, dds::Durability::kLatched),
      in_(node_, dds::kCalibratedTopic) {
  for (size_t k = 0; k < rig_.joints.size(); ++k)
    for (const std::string* u : {&rig_.joints[k].proximal, &rig_.joints[k].distal}) joints_of_[*u].push_back(k);
  std::fprintf(stderr, "magdot-tracking: waiting for %s\n", dds::kCalibrationTopic);
}

// The first document of this rig is the one used: its skin correction and
// background references change the estimates. Another rig's, or one that
// does not fit this rig, is refused and counted.
void TrackingService::take_calibration(const msg::CalibrationDoc& d) {
  const std::string rig_name = dds::rig_name(rig_);
  try {
    if (d.rig() != rig_name)
      fail(dds::kCalibrationTopic, 0, "rig", "for rig '" + d.rig().to_string() + "', not '" + rig_name + "'");
    if (!d.yaml().empty()) {
      cal_ = calibration::parse_calibration(d.yaml(), std::string(dds::kCalibrationTopic) + " (" + d.source() + ")");
      cal_->check_against(rig_);
    }
  } catch (const Error& e) {
    cal_.reset();
    c_.refuse("magdot-tracking", "calibration", e.what());
    return;
  }
  std::fprintf(stderr, "magdot-tracking: calibration %s\n",
               d.yaml().empty() ? "none (uncorrected frames)" : d.source().c_str());
  stage_ = std::make_unique<pipeline::TrackingStage>(
      rig_, cal_ ? &*cal_ : nullptr, o_.method, o_.localizer,
      [this](const Joint& j, double t, const JointEstimate& e) { publish(j, t, e); }, o_.smoothing);
  // Each joint's frames go to the stage in time order across its two units,
  // as replay reads them; a frame is counted by the first of its joints.
  order_.clear();
  for (size_t k = 0; k < rig_.joints.size(); ++k) {
    const Joint& j = rig_.joints[k];
    order_.push_back(std::make_unique<pipeline::TimeOrderBuffer>(
        std::vector<std::string>{j.proximal, j.distal}, o_.reorder_window_s, kMaxHeld,
        [this, k](const UnitFrame& f) { stage_->feed(k, f, joints_of_.at(f.unit).front() == k); }));
  }
}

void TrackingService::publish(const Joint& j, double t, const JointEstimate& e) {
  // The proximal frame this estimate belongs to; it and the frames before
  // it are done with.
  auto& q = in_flight_[j.id];
  const auto at = q.find(t);
  const dds::Count seq = at == q.end() ? 0 : at->second;
  q.erase(q.begin(), q.upper_bound(t));
  msg::JointAngles m = dds::joint_angles_msg(j, t, e, session_[j.proximal], seq);
  if (angles_out_.write(m))
    ++c_.published;
  else
    ++c_.lost_after["unsent"];
  for (auto& p : dds::magnet_pose_msgs(rig_, j, t, e))
    if (!poses_out_.write(p)) ++unsent_poses_;
}

void TrackingService::handle(const msg::UnitFrame& m) {
  try {
    UnitFrame f = dds::accept_frame(m, rig_, gaps_, dds::kCalibratedTopic);
    // A new session of a unit (its source restarted): its frame times start
    // afresh, so what waits is solved and the order starts anew.
    auto [it, fresh] = session_.try_emplace(f.unit, m.session());
    const auto of = joints_of_.find(f.unit);
    if (!fresh && it->second != m.session()) {
      drain();
      for (auto& o : order_) o->restart();
      if (of != joints_of_.end())
        for (size_t k : of->second) in_flight_[rig_.joints[k].id].clear();
      it->second = m.session();
    }
    c_.stream_stamp_ns = std::max(c_.stream_stamp_ns, m.stamp_ns());
    if (of == joints_of_.end()) {  // a unit of no joint: counted, and done with
      stage_->feed(f);
      return;
    }
    for (size_t k : of->second) {
      if (rig_.joints[k].proximal != f.unit) continue;
      auto& q = in_flight_[rig_.joints[k].id];
      q[f.t_s] = m.seq();
      if (q.size() > kMaxHeld + 2) q.erase(q.begin());
    }
    for (size_t i = 0; i + 1 < of->second.size(); ++i) order_[of->second[i]]->push(f);
    order_[of->second.back()]->push(std::move(f));
  } catch (const Error& e) {
    c_.refuse("magdot-tracking", e.key(), e.what());
  }
}

void TrackingService::drain() {
  if (!stage_) return;
  // In time order across the joints, as one stream would have given them:
  // the body model takes every joint's readings in step.
  for (;;) {
    std::optional<double> next;
    for (const auto& o : order_)
      if (const auto t = o->earliest(); t && (!next || *t < *next)) next = t;
    if (!next) break;
    for (auto& o : order_) o->release_until(*next);
  }
  stage_->finish();
}

void TrackingService::sync() {
  dds::count_input(c_, in_, gaps_);
  if (!stage_) return;
  const auto& k = stage_->counts();
  c_.consumed = static_cast<dds::Count>(k.frames - k.proximal);
  c_.lost_after["unpaired"] = static_cast<dds::Count>(k.unpaired);
  c_.lost_after["unsolved"] = static_cast<dds::Count>(k.unsolved);
}

void TrackingService::step(std::chrono::milliseconds timeout) {
  if (!stage_) {
    if (const auto d = cal_in_.pop(timeout)) take_calibration(*d);
    sync();
    status_.tick(c_);
    return;
  }
  const auto m = in_.pop(timeout);
  if (m) {
    last_frame_ = std::chrono::steady_clock::now();
    idle_ = false;
    handle(*m);
  } else if (!idle_ && std::chrono::steady_clock::now() - last_frame_ > kIdleFlush) {
    drain();
    idle_ = true;
  }
  sync();
  status_.tick(c_);
}

void TrackingService::stop(std::chrono::milliseconds deadline) {
  // What a stop left in the queue was received, and is dropped.
  c_.dropped_by["at stop"] = in_.detach();
  // The held frames' angles go out within the stop's deadline too: a
  // reader that stopped answering (killed) would make each wait.
  const auto end = std::chrono::steady_clock::now() + deadline;
  const auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()));
  };
  angles_out_.give_up_after(end);
  poses_out_.give_up_after(end);
  drain();
  c_.unacknowledged = static_cast<dds::Count>(angles_out_.close(left()));
  poses_out_.close(left());
  sync();
  dds::count_latency(c_, in_);
  if (stage_) {
    long late = 0;
    for (const auto& o : order_) late += o->late();
    std::fprintf(stderr,
                 "magdot-tracking: %s, %ld out of time order (in a joint's streams), %llu came after a later frame "
                 "of their unit\n",
                 pipeline::format_counts(stage_->counts()).c_str(), late, gaps_.reordered());
  }
  if (unsent_poses_ > 0) std::fprintf(stderr, "magdot-tracking: %llu magnet poses not sent\n", unsent_poses_);
  status_.final(c_);
}

}  // namespace magdot::tracking
