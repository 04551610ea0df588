// magdot echo --format mcap: the named topics into one MCAP file (profile
// ros2; schemas ros2msg, messages CDR as on the wire; docs/formats.md), so
// Foxglove and rosbag2 open it and `magdot replay` / `magdot-acquisition`
// read its raw frames back. With --rig and magdot/skeleton, also ROS 2's
// /joint_states and /tf of each skeleton, and /tf_static and
// /robot_description once, as magdot-ros2-bridge publishes them.
//
// Each message's log time is when it was written (the wall clock, never
// going back), its publish time the sample's own stamp. Unit frames go
// through the time-order buffer first, as in a raw recording, so a raw
// channel reads back in frame-time order.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "common/error.h"
#include "common/kinematics.h"
#include "common/limits.h"
#include "common/rig.h"
#include "dds/cdr.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "echo.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "mcap/mcap.h"
#include "mcap/ros2msg.h"
#include "pipeline/time_order.h"
#include "ros2/messages.h"
#include "ros2/robot_model.h"
#include "ros2/urdf.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"
#include "tf2_msgsPubSubTypes.h"

namespace magdot::cli {
namespace {


uint64_t as_time(int64_t stamp_ns) { return stamp_ns > 0 ? static_cast<uint64_t>(stamp_ns) : 0; }

// The file, with log times that never go back.
class Recorder {
 public:
  explicit Recorder(const std::string& path) : w_(path, "ros2") {}
  uint16_t channel(const std::string& topic, const std::string& type) {
    auto s = schemas_.find(type);
    if (s == schemas_.end()) s = schemas_.emplace(type, w_.add_schema(type, "ros2msg", mcap::ros2msg_schema(type))).first;
    return w_.add_channel(s->second, topic, "cdr");
  }
  void write(uint16_t channel, int64_t stamp_ns, const std::string& cdr) {
    last_ = std::max(last_, static_cast<uint64_t>(dds::wall_clock_ns()));
    w_.write(channel, last_, as_time(stamp_ns), cdr);
  }
  void close() { w_.close(); }
  uint64_t messages() const { return w_.messages(); }

 private:
  mcap::McapWriter w_;
  std::map<std::string, uint16_t> schemas_;
  uint64_t last_ = 0;
};

// One topic's reader and what becomes of its samples.
struct Tap {
  virtual ~Tap() = default;
  virtual bool poll(std::chrono::milliseconds timeout) = 0;  // true when a sample came
  virtual void finish() {}
  virtual long pending() = 0;
  virtual long overflowed() const = 0;
  virtual long lost() const = 0;
  virtual long rejected() const = 0;
  std::string topic;
  long taken = 0;
};

template <typename PubSub>
struct TopicTap : Tap {
  using Sample = typename PubSub::type;
  TopicTap(dds::Node& node, const std::string& t, dds::Durability d, std::function<void(const Sample&)> take)
      : reader(node, t, d), on_sample(std::move(take)) {
    topic = t;
  }
  bool poll(std::chrono::milliseconds timeout) override {
    auto s = reader.pop(timeout);
    if (!s) return false;
    on_sample(*s);
    ++taken;
    return true;
  }
  long pending() override { return static_cast<long>(reader.pending()); }
  long overflowed() const override { return static_cast<long>(reader.overflowed()); }
  long lost() const override { return static_cast<long>(reader.lost()); }
  long rejected() const override { return static_cast<long>(reader.rejected()); }
  dds::Reader<PubSub> reader;
  std::function<void(const Sample&)> on_sample;
};

// The message type of each MagDot topic (idl/ros2msg/magdot_msgs).
const std::map<std::string, std::string>& magdot_types() {
  static const std::map<std::string, std::string> t = {
      {dds::kRawTopic, "magdot_msgs/msg/UnitFrame"},        {dds::kCalibratedTopic, "magdot_msgs/msg/UnitFrame"},
      {dds::kMagnetPoseTopic, "magdot_msgs/msg/MagnetPose"}, {dds::kJointAnglesTopic, "magdot_msgs/msg/JointAngles"},
      {dds::kSkeletonTopic, "magdot_msgs/msg/Skeleton"},     {dds::kCalibrationTopic, "magdot_msgs/msg/CalibrationDoc"},
      {dds::kStatusTopic, "magdot_msgs/msg/Status"}};
  return t;
}

}  // namespace

long echo_mcap(const EchoOpts& o) {
  if (o.out == "-") fail("", 0, "--out", "an MCAP file is written to a file, not standard output");
  std::optional<Rig> rig;
  std::optional<ros2::RobotModel> model;
  if (!o.rig.empty()) {
    rig = load_rig(o.rig);
    model = ros2::robot_model(*rig, build_body(*rig, default_geometry(*rig)), dds::rig_name(*rig));
  }
  Recorder rec(o.out);
  dds::Node node("magdot-echo", dds::domain_from_env(o.domain));
  std::vector<std::unique_ptr<Tap>> taps;
  // Unit frames wait in the time-order buffer; it holds their keys (the
  // frame's `line`), the samples wait here.
  std::map<long, std::pair<uint16_t, msg::UnitFrame>> held;
  long next_key = 0;
  constexpr size_t kMaxHeld = 100000;
  pipeline::TimeOrderBuffer order({}, o.reorder_window_s, kMaxHeld, [&](const UnitFrame& f) {
    auto it = held.find(f.line);
    rec.write(it->second.first, it->second.second.stamp_ns(), dds::to_cdr<msg::UnitFramePubSubType>(it->second.second));
    held.erase(it);
  });
  for (const auto& t : o.topics) {
    const uint16_t ch = rec.channel(t, magdot_types().at(t));
    if (t == dds::kRawTopic || t == dds::kCalibratedTopic) {
      taps.push_back(std::make_unique<TopicTap<msg::UnitFramePubSubType>>(
          node, t, echo_durability(t), [&, ch](const msg::UnitFrame& m) {
            UnitFrame f;
            f.unit = m.unit().to_string();
            f.t_s = dds::to_seconds(m.stamp_ns());
            f.line = next_key;
            held.emplace(next_key++, std::make_pair(ch, m));
            order.push(std::move(f));
          }));
    } else if (t == dds::kMagnetPoseTopic) {
      taps.push_back(std::make_unique<TopicTap<msg::MagnetPosePubSubType>>(
          node, t, echo_durability(t),
          [&, ch](const msg::MagnetPose& m) { rec.write(ch, m.stamp_ns(), dds::to_cdr<msg::MagnetPosePubSubType>(m)); }));
    } else if (t == dds::kJointAnglesTopic) {
      taps.push_back(std::make_unique<TopicTap<msg::JointAnglesPubSubType>>(
          node, t, echo_durability(t),
          [&, ch](const msg::JointAngles& m) { rec.write(ch, m.stamp_ns(), dds::to_cdr<msg::JointAnglesPubSubType>(m)); }));
    } else if (t == dds::kSkeletonTopic) {
      uint16_t js = 0, tf = 0;
      if (model) {
        js = rec.channel("/joint_states", "sensor_msgs/msg/JointState");
        tf = rec.channel("/tf", "tf2_msgs/msg/TFMessage");
        const uint16_t tfs = rec.channel("/tf_static", "tf2_msgs/msg/TFMessage");
        const uint16_t desc = rec.channel("/robot_description", "std_msgs/msg/String");
        std_msgs::msg::String d;
        d.data(ros2::urdf(*model));
        rec.write(tfs, 0, dds::to_cdr<tf2_msgs::msg::TFMessagePubSubType>(ros2::static_transforms(*model, 0)));
        rec.write(desc, 0, dds::to_cdr<std_msgs::msg::StringPubSubType>(d));
      }
      taps.push_back(std::make_unique<TopicTap<msg::SkeletonPubSubType>>(
          node, t, echo_durability(t), [&, ch, js, tf](const msg::Skeleton& m) {
            rec.write(ch, m.stamp_ns(), dds::to_cdr<msg::SkeletonPubSubType>(m));
            if (!model) return;
            const auto angles = ros2::skeleton_angles(m);
            rec.write(js, m.stamp_ns(),
                      dds::to_cdr<sensor_msgs::msg::JointStatePubSubType>(ros2::joint_state(*model, m.stamp_ns(), angles)));
            rec.write(tf, m.stamp_ns(),
                      dds::to_cdr<tf2_msgs::msg::TFMessagePubSubType>(ros2::moving_transforms(*model, m.stamp_ns(), angles)));
          }));
    } else if (t == dds::kCalibrationTopic) {
      taps.push_back(std::make_unique<TopicTap<msg::CalibrationDocPubSubType>>(
          node, t, echo_durability(t),
          [&, ch](const msg::CalibrationDoc& m) { rec.write(ch, m.stamp_ns(), dds::to_cdr<msg::CalibrationDocPubSubType>(m)); }));
    } else {
      taps.push_back(std::make_unique<TopicTap<msg::StatusPubSubType>>(
          node, t, echo_durability(t),
          [&, ch](const msg::Status& m) { rec.write(ch, m.stamp_ns(), dds::to_cdr<msg::StatusPubSubType>(m)); }));
    }
  }
  EchoStop stop(o);
  long n = 0;
  while (!stop.reached(n)) {
    bool any = false;
    for (auto& t : taps)
      while (!stop.reached(n) && t->poll(std::chrono::milliseconds(0))) any = true, ++n, stop.took();
    // Nothing held anywhere: wait on the first reader a little.
    if (!any && taps.front()->poll(std::chrono::milliseconds(20))) ++n, stop.took();
  }
  order.flush();
  long left = 0, dropped = 0, lost = 0, rejected = 0;
  for (const auto& t : taps) {
    left += t->pending(), dropped += t->overflowed(), lost += t->lost(), rejected += t->rejected();
    std::fprintf(stderr, "magdot echo: %ld samples from %s\n", t->taken, t->topic.c_str());
  }
  if (left > 0) std::fprintf(stderr, "magdot echo: %ld samples left unwritten at the stop\n", left);
  if (dropped > 0) std::fprintf(stderr, "magdot echo: %ld samples dropped (queue overflow)\n", dropped);
  if (order.late() > 0)
    std::fprintf(stderr, "magdot echo: %ld frames came later than --reorder-window: the raw channel is out of order\n",
                 order.late());
  dds::flush_middleware_log();
  rec.close();
  std::fprintf(stderr, "magdot echo: %llu messages in %s\n", static_cast<unsigned long long>(rec.messages()), o.out.c_str());
  std::fprintf(stderr, "echo: received=%ld unwritten=%ld dropped=%ld lost.middleware=%ld lost.rejected=%ld lost.oversize=%ld\n",
               n, left, dropped, lost, rejected, static_cast<long>(dds::middleware_oversize()));
  std::fflush(stderr);
  dds::arm_exit_watchdog("magdot echo");
  return n;
}

}  // namespace magdot::cli
