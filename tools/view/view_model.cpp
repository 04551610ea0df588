#include "view/view_model.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/results_csv.h"
#include "common/error.h"
#include "dds/cdr.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "mcap/mcap.h"

namespace magdot::view {
namespace {

using nlohmann::json;

json pose_json(const Pose& p) {
  const Eigen::Quaterniond q(p.R);
  return json::array({p.t.x(), p.t.y(), p.t.z(), q.w(), q.x(), q.y(), q.z()});
}

// NaN is no JSON number: null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

ViewModel::ViewModel(const Rig& rig) : rig_(rig), body_(build_body(rig, default_geometry(rig))) {}

std::string ViewModel::body_message(const std::string& mode) const {
  json segs = json::array();
  for (const auto& s : body_.segments) {
    json bones = json::array();
    for (const auto& c : body_.segments)
      if (c.parent >= 0 && body_.segments[static_cast<size_t>(c.parent)].id == s.id)
        bones.push_back({c.rest_in_parent.t.x(), c.rest_in_parent.t.y(), c.rest_in_parent.t.z()});
    segs.push_back({{"id", s.id},
                    {"parent", s.parent < 0 ? json(nullptr) : json(body_.segments[static_cast<size_t>(s.parent)].id)},
                    {"joint", s.joint},
                    {"bones", bones}});
  }
  json joints = json::array();
  for (const auto& j : rig_.joints) joints.push_back({{"id", j.id}, {"dof", j.dof}});
  json units = json::array();
  for (const auto& u : rig_.units) units.push_back(u.id);
  return json{{"type", "body"}, {"mode", mode}, {"segments", segs}, {"joints", joints}, {"units", units}}.dump();
}

SkeletonFrame ViewModel::from_msg(const msg::Skeleton& s) {
  SkeletonFrame f;
  f.stamp_ns = s.stamp_ns();
  f.seq = s.seq();
  for (const auto& p : s.segments()) {
    const auto& q = p.orientation_wxyz();
    f.segments[p.segment().to_string()] = {Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix(),
                                           Eigen::Vector3d(p.position_mm()[0], p.position_mm()[1], p.position_mm()[2])};
  }
  for (const auto& j : s.joints())
    f.joints[j.joint().to_string()] = {j.theta_deg(), j.phi_deg(), j.sigma_theta_deg(), j.sigma_phi_deg(), j.quality(),
                                       std::isfinite(j.theta_deg())};
  return f;
}

std::string ViewModel::skeleton_message(const SkeletonFrame& f) const {
  json segs = json::object(), units = json::object(), joints = json::object();
  for (const auto& [id, p] : f.segments) segs[id] = pose_json(p);
  // The units where the segments put them: the joints' angles back from
  // the segments' poses, then the kinematics that placed the units.
  bool whole = true;
  for (const auto& s : body_.segments) whole &= f.segments.count(s.id) > 0;
  if (whole)
    for (const auto& [id, p] : body_.unit_poses(rig_, Pose{}, body_.joint_angles(f.segments), {})) units[id] = pose_json(p);
  for (const auto& [id, j] : f.joints)
    joints[id] = {{"theta", number(j.theta)}, {"phi", number(j.phi)}, {"sigma_theta", number(j.sigma_theta)},
                  {"sigma_phi", number(j.sigma_phi)}, {"quality", j.quality}, {"known", j.known}};
  return json{{"type", "skeleton"}, {"stamp_ns", f.stamp_ns}, {"seq", f.seq}, {"segments", segs}, {"units", units},
              {"joints", joints}}
      .dump();
}

std::string ViewModel::recording_message(const std::vector<SkeletonFrame>& frames) const {
  std::string s = R"({"type":"recording","frames":[)";
  for (size_t i = 0; i < frames.size(); ++i) s += (i ? "," : "") + skeleton_message(frames[i]);
  return s + "]}";
}

std::string ViewModel::status_message(const msg::Status& s, double age_s) {
  return json{{"type", "status"},          {"service", s.service().to_string()}, {"rate_hz", number(s.rate_hz())},
              {"received", s.received()},  {"published", s.published()},         {"consumed", s.consumed()},
              {"dropped", s.dropped()},    {"refused", s.refused()},             {"lost", s.lost()},
              {"sessions", s.sessions()},  {"last_error", s.last_error().to_string()}, {"age_s", age_s}}
      .dump();
}

std::string ViewModel::angles_message(const std::vector<msg::JointAngles>& rows) {
  json r = json::array();
  for (const auto& a : rows)
    r.push_back({static_cast<double>(a.stamp_ns()) * 1e-9, a.joint().to_string(), number(a.theta_deg()),
                 number(a.phi_deg()), number(a.sigma_theta_deg()), number(a.sigma_phi_deg()), a.quality()});
  return json{{"type", "angles"}, {"rows", r}}.dump();
}

std::vector<SkeletonFrame> ViewModel::read_recording(const std::string& path) const {
  std::vector<SkeletonFrame> frames;
  if (mcap::is_mcap(path)) {
    mcap::McapReader r(path);
    r.read([&](const mcap::Schema& s, const mcap::Channel& c, const mcap::Message& m) {
      if (c.topic != "magdot/skeleton" || s.name != "magdot_msgs/msg/Skeleton") return true;
      const auto k = dds::from_cdr<msg::SkeletonPubSubType>(m.data);
      if (!k) fail(path, 0, "magdot/skeleton", "message " + std::to_string(m.sequence) + " is no Skeleton in CDR");
      frames.push_back(from_msg(*k));
      return true;
    });
  } else {
    std::vector<std::string> ids;
    for (const auto& seg : body_.segments) ids.push_back(seg.id);
    for (auto& r : read_skeleton(path, &ids)) {
      SkeletonFrame f;
      f.stamp_ns = std::llround(r.t_s * 1e9);
      f.seq = frames.size();
      f.segments = std::move(r.segments);
      frames.push_back(std::move(f));
    }
  }
  if (frames.empty()) fail(path, 0, "", "no skeleton in the file");
  for (const auto& f : frames)
    for (const auto& s : body_.segments)
      if (!f.segments.count(s.id))
        fail(path, 0, "segment", "the skeleton at " + std::to_string(f.stamp_ns * 1e-9) + " s has no segment '" + s.id +
                                     "' of " + rig_.source);
  return frames;
}

}  // namespace magdot::view
