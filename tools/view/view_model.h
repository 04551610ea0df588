#pragma once
// What the viewer's page is sent (docs/view.md), as JSON text: the body
// once (segments, their bones, units, joints), then per skeleton every
// segment's and unit's pose and every joint's angles, the joint angles in
// batches (for the traces), and each service's status. A recorded skeleton
// (CSV of `magdot echo magdot/skeleton`, or the magdot/skeleton channel of
// an MCAP file) is sent whole, for the page's time slider.
#include <map>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "magdot_idl/magdot.h"

namespace magdot::view {

struct SkeletonFrame {
  int64_t stamp_ns = 0;
  uint64_t seq = 0;
  std::map<std::string, Pose> segments;
  struct JointState {
    double theta = 0, phi = 0, sigma_theta = 0, sigma_phi = 0;
    unsigned long quality = 0;
    bool known = false;
  };
  std::map<std::string, JointState> joints;
};

class ViewModel {
 public:
  explicit ViewModel(const Rig& rig);
  std::string body_message(const std::string& mode) const;  // mode: "live" or "playback"
  std::string skeleton_message(const SkeletonFrame& f) const;
  std::string recording_message(const std::vector<SkeletonFrame>& frames) const;
  static std::string status_message(const msg::Status& s, double age_s);
  static std::string angles_message(const std::vector<msg::JointAngles>& rows);

  static SkeletonFrame from_msg(const msg::Skeleton& s);
  // A recorded skeleton: CSV, or MCAP (told apart by the magic). Throws
  // Error naming the file and line or message of bad input.
  std::vector<SkeletonFrame> read_recording(const std::string& path) const;

 private:
  const Rig& rig_;
  Body body_;
};

}  // namespace magdot::view
