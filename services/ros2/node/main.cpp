// magdot-ros2-bridge: the body model's skeleton as ROS 2 topics
// (rt/joint_states, rt/tf, rt/tf_static, rt/robot_description), so rviz2,
// robot_state_publisher and rosbag2 read the body. The logic is Ros2Bridge.
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/service.h"
#include "ros2/messages.h"
#include "ros2/node/ros2_bridge.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot ROS 2 bridge: magdot/skeleton -> rt/joint_states, rt/tf, rt/tf_static, rt/robot_description",
               "magdot-ros2-bridge"};
  dds::ServiceOptions so;
  std::string rig_path;
  ros2::Ros2BridgeOptions o;
  app.add_option("--rig", rig_path, "Rig YAML file with a body section (config/rigs/body.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--body", o.body_id, "Id of the body to take from magdot/skeleton (default: the rig file's name)");
  app.add_option("--robot", o.robot, "Robot name of the URDF on rt/robot_description (default: the body id)");
  dds::add_service_options(app, so);
  app.footer("--wait-subscribers N waits for N readers of rt/joint_states and of rt/tf before taking input.");
  return dds::run_service(app, so, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    ros2::Ros2Bridge bridge(rig, o, dds::domain_from_env(so.domain));
    dds::wait_for_subscribers(bridge.joint_states(), so, ros2::kJointStatesTopic);
    dds::wait_for_subscribers(bridge.tf(), so, ros2::kTfTopic);
    dds::run_until_stopped(bridge, "magdot-ros2-bridge");
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
