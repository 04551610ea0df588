// magdot-body-model: takes every joint's angles from magdot/joint_angles and
// publishes the whole body on magdot/skeleton: every segment's pose (by the
// rig's body tree) and every joint's latest angles. A skeleton goes out once
// every joint has a newer reading than the last one, or --max-wait after the
// first newer reading, so one joint gone quiet does not stop the stream.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

#include "body_model/skeleton.h"
#include "common/error.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot body-model service: magdot/joint_angles -> magdot/skeleton", "magdot-body-model"};
  dds::ServiceOptions so;
  std::string rig_path, body_id;
  double max_wait_s = 0.1;
  app.add_option("--rig", rig_path, "Rig YAML file with a body section (config/rigs/body.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--body", body_id, "Id of the body on magdot/skeleton (default: the rig file's name)");
  app.add_option("--max-wait", max_wait_s,
                 "Seconds to wait for the other joints once one has a newer reading (default 0.1)")
      ->check(CLI::PositiveNumber);
  dds::add_service_options(app, so);
  return dds::run_service(app, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    body_model::Skeleton skeleton(rig);
    if (body_id.empty()) body_id = dds::rig_name(rig);
    if (body_id.size() > 32) fail("", 0, "--body", "longer than 32 characters");

    dds::Node node("magdot-body-model", dds::domain_from_env(so.domain));
    dds::StatusReporter status(node, "body_model");
    dds::Writer<msg::SkeletonPubSubType> out(node, dds::kSkeletonTopic);
    dds::wait_for_subscribers(out, so, dds::kSkeletonTopic);
    dds::Reader<msg::JointAnglesPubSubType> in(node, dds::kJointAnglesTopic);

    dds::Counters c;
    double last_t = -std::numeric_limits<double>::infinity();
    bool in_round = false;  // a joint has a reading newer than the last skeleton
    auto round_start = std::chrono::steady_clock::now();
    uint64_t seq = 0;
    auto publish = [&] {
      msg::Skeleton s;
      s.body(body_id);
      s.seq(seq++);
      s.stamp_ns(dds::to_stamp_ns(*skeleton.latest_t()));
      for (const auto& p : skeleton.segments()) {
        msg::SegmentPose m;
        m.segment(p.segment);
        const Eigen::Quaterniond q(p.world.R);
        for (int i = 0; i < 3; ++i) m.position_mm()[i] = p.world.t[i];
        m.orientation_wxyz() = {q.w(), q.x(), q.y(), q.z()};
        s.segments().push_back(m);
      }
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      for (const auto& id : skeleton.joints()) {
        const Joint& j = *rig.find_joint(id);
        msg::JointAngles a;
        a.joint(id);
        a.dof(static_cast<uint8_t>(j.dof));
        const auto& r = skeleton.reading(id);
        a.stamp_ns(r ? dds::to_stamp_ns(r->t_s) : 0);
        a.theta_deg(r ? r->angles.theta_deg : kNaN);
        a.phi_deg(r && j.dof == 2 ? r->angles.phi_deg : kNaN);
        a.sigma_theta_deg(r ? r->sigma_theta_deg : kNaN);
        a.sigma_phi_deg(r && j.dof == 2 ? r->sigma_phi_deg : kNaN);
        a.quality(r ? r->quality : 0);
        s.joints().push_back(a);
      }
      if (out.write(s)) ++c.published;
      last_t = *skeleton.latest_t();
      in_round = false;
    };
    while (!dds::stop_requested()) {
      const auto m = in.pop(std::chrono::milliseconds(20));
      status.tick(c);
      if (m) {
        ++c.received;
        try {
          body_model::JointReading r;
          r.t_s = dds::to_seconds(m->stamp_ns());
          r.angles = {m->theta_deg(), m->phi_deg()};
          r.sigma_theta_deg = m->sigma_theta_deg();
          r.sigma_phi_deg = m->sigma_phi_deg();
          r.quality = m->quality();
          if (!skeleton.update(m->joint().to_string(), r)) {
            ++c.dropped;  // older than what the joint holds
            continue;
          }
          if (!in_round) in_round = true, round_start = std::chrono::steady_clock::now();
        } catch (const Error& e) {
          c.refuse("magdot-body-model", e.what());
        }
      }
      if (!in_round) continue;
      const bool complete = skeleton.updated_since(last_t) == skeleton.joints().size();
      const bool waited = std::chrono::steady_clock::now() - round_start > std::chrono::duration<double>(max_wait_s);
      if (complete || waited) publish();
    }
    c.dropped += in.pending() + in.overflowed();  // what a stop left in the queue; what overflowed it
    out.flush(std::chrono::seconds(5));
    status.final(c);
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
