#pragma once
// The body-model service's logic over DDS: every joint's angles from
// magdot/joint_angles, the whole body on magdot/skeleton: one skeleton per
// frame of the rig's first joint, numbered by that frame (cadence.h), with
// every joint's reading nearest its time. main.cpp parses the options and
// runs it.
#include <chrono>
#include <map>
#include <string>

#include "body_model/cadence.h"
#include "body_model/skeleton.h"
#include "common/rig.h"
#include "dds/service_loop.h"
#include "dds/status.h"

namespace magdot::body_model {

struct BodyModelOptions {
  std::string body_id;      // the body's id on magdot/skeleton (empty: the rig's name)
  double max_wait_s = 0.1;  // seconds a skeleton waits for the joints that have not reached its time
};

class BodyModelService : public dds::ServiceNode {
 public:
  // Throws Error when the rig has no body, or the body id is too long.
  BodyModelService(const Rig& rig, const BodyModelOptions& o, int domain);
  dds::Writer<msg::SkeletonPubSubType>& output() { return out_; }
  void step(std::chrono::milliseconds timeout) override;
  void stop(std::chrono::milliseconds deadline) override;
  const dds::Counters& counters() const override { return c_; }

 private:
  void handle(const msg::JointAngles& m);
  void publish(const Beat& b);
  void sync();

  const Rig& rig_;
  BodyModelOptions o_;
  Skeleton skeleton_;
  Cadence cadence_;
  dds::Node node_;
  dds::StatusReporter status_;
  dds::Writer<msg::SkeletonPubSubType> out_;
  dds::Reader<msg::JointAnglesPubSubType> in_;
  dds::Counters c_;
  dds::SequenceGaps gaps_;  // per joint: the proximal frames that gave no angle here
  std::map<std::string, dds::Count> session_;
  dds::Count unsent_ = 0;
};

}  // namespace magdot::body_model
