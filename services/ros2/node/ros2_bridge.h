#pragma once
// The ROS 2 bridge over DDS (docs/ros2.md): magdot/skeleton in, ROS 2's
// topics out: rt/joint_states and rt/tf per skeleton, rt/tf_static and
// rt/robot_description (the URDF) once, latched. Its writers keep the last
// samples only (ROS 2's QoS), so no outside reader can hold back the body
// model or the stages before it. main.cpp parses the options and runs it.
#include <chrono>
#include <string>

#include "dds/node.h"
#include "dds/service_loop.h"
#include "dds/status.h"
#include "ros2/robot_model.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"
#include "tf2_msgsPubSubTypes.h"

namespace magdot::ros2 {

// ROS 2's QoS of the four topics (rclcpp's defaults, tf2_ros's and
// robot_state_publisher's): joint states keep-last 10, tf keep-last 100,
// both reliable and volatile; the static ones reliable, transient-local,
// keep-last 1.
inline constexpr int32_t kJointStatesDepth = 10;
inline constexpr int32_t kTfDepth = 100;
eprosima::fastdds::dds::DataWriterQos ros2_qos(int32_t depth, bool latched);

struct Ros2BridgeOptions {
  std::string body_id;  // the body taken from magdot/skeleton (empty: the rig's name)
  std::string robot;    // the URDF's robot name (empty: the body id)
};

class Ros2Bridge : public dds::ServiceNode {
 public:
  // Throws Error when the rig's body cannot be written as a robot model.
  Ros2Bridge(const Rig& rig, const Ros2BridgeOptions& o, int domain);
  const RobotModel& model() const { return model_; }
  dds::Writer<sensor_msgs::msg::JointStatePubSubType>& joint_states() { return joint_states_; }
  dds::Writer<tf2_msgs::msg::TFMessagePubSubType>& tf() { return tf_; }
  void step(std::chrono::milliseconds timeout) override;
  void stop(std::chrono::milliseconds deadline) override;
  const dds::Counters& counters() const override { return c_; }

 private:
  void handle(const msg::Skeleton& s);

  std::string body_id_;
  RobotModel model_;
  dds::Node node_;
  dds::StatusReporter status_;
  dds::Writer<sensor_msgs::msg::JointStatePubSubType> joint_states_;
  dds::Writer<tf2_msgs::msg::TFMessagePubSubType> tf_;
  dds::Writer<tf2_msgs::msg::TFMessagePubSubType> tf_static_;
  dds::Writer<std_msgs::msg::StringPubSubType> description_;
  dds::Reader<msg::SkeletonPubSubType> in_;
  dds::Counters c_;
  dds::SequenceGaps gaps_;
};

}  // namespace magdot::ros2
