#include "ros2/node/ros2_bridge.h"

#include "common/error.h"
#include "common/kinematics.h"
#include "dds/convert.h"
#include "ros2/messages.h"
#include "ros2/urdf.h"

namespace magdot::ros2 {
namespace fdds = eprosima::fastdds::dds;

fdds::DataWriterQos ros2_qos(int32_t depth, bool latched) {
  fdds::DataWriterQos q = dds::Node::writer_qos(dds::Durability::kStream);
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.durability().kind = latched ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.resource_limits().max_samples_per_instance = depth;
  q.resource_limits().max_samples = depth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().allocated_samples = depth;
  return q;
}

Ros2Bridge::Ros2Bridge(const Rig& rig, const Ros2BridgeOptions& o, int domain)
    : body_id_(o.body_id.empty() ? dds::rig_name(rig) : o.body_id),
      model_(robot_model(rig, build_body(rig, default_geometry(rig)), o.robot.empty() ? body_id_ : o.robot)),
      node_("magdot-ros2-bridge", domain),
      status_(node_, "ros2_bridge"),
      joint_states_(node_, kJointStatesTopic, ros2_qos(kJointStatesDepth, false)),
      tf_(node_, kTfTopic, ros2_qos(kTfDepth, false)),
      tf_static_(node_, kTfStaticTopic, ros2_qos(1, true)),
      description_(node_, kRobotDescriptionTopic, ros2_qos(1, true)),
      in_(node_, dds::kSkeletonTopic) {
  std_msgs::msg::String d;
  d.data(urdf(model_));
  tf2_msgs::msg::TFMessage fixed = static_transforms(model_, 0);
  if (!description_.write(d) || !tf_static_.write(fixed))
    fail(kRobotDescriptionTopic, 0, "", "cannot publish the robot model");
}

void Ros2Bridge::handle(const msg::Skeleton& s) {
  try {
    const std::string body = s.body().to_string();
    if (body != body_id_) fail(dds::kSkeletonTopic, 0, "body", "a skeleton of body '" + body + "', not '" + body_id_ + "'");
    if (!gaps_.feed(body, s.session(), s.seq()))
      fail(dds::kSkeletonTopic, 0, "seq", "sequence number " + std::to_string(s.seq()) +
                                             " jumps further than its body could have sent");
    const auto angles = skeleton_angles(s);
    auto js = joint_state(model_, s.stamp_ns(), angles);
    auto tf = moving_transforms(model_, s.stamp_ns(), angles);
    c_.stream_stamp_ns = std::max(c_.stream_stamp_ns, static_cast<int64_t>(s.stamp_ns()));
    if (joint_states_.write(js) && tf_.write(tf))
      ++c_.published;
    else
      ++c_.lost_after["unsent"];
  } catch (const Error& e) {
    c_.refuse("magdot-ros2-bridge", e.key(), e.what());
  }
}

void Ros2Bridge::step(std::chrono::milliseconds timeout) {
  if (const auto m = in_.pop(timeout)) handle(*m);
  dds::count_input(c_, in_, gaps_);
  status_.tick(c_);
}

void Ros2Bridge::stop(std::chrono::milliseconds deadline) {
  c_.dropped_by["at stop"] = in_.detach();
  c_.unacknowledged = static_cast<dds::Count>(joint_states_.close(deadline) + tf_.close(deadline));
  tf_static_.close(std::chrono::milliseconds(0));
  description_.close(std::chrono::milliseconds(0));
  dds::count_input(c_, in_, gaps_);
  dds::count_latency(c_, in_);
  status_.final(c_);
}

}  // namespace magdot::ros2
