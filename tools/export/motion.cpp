#include "export/motion.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "common/csv.h"
#include "common/error.h"
#include "common/results_csv.h"

namespace magdot::exporting {
namespace {

std::map<std::string, Pose> posed(const Rig& rig, const Body& body, const std::map<std::string, Angles>& angles) {
  std::map<std::string, Pose> segments;
  body.unit_poses(rig, Pose{}, angles, {}, &segments);
  return segments;
}

Motion from_angles(const Rig& rig, const Body& body, const std::string& path) {
  Motion m;
  std::map<std::string, Angles> last;
  std::optional<double> t;
  std::map<std::string, Angles> now;
  auto close_frame = [&] {
    if (!t) return;
    for (const auto& j : rig.joints)
      if (!now.count(j.id) && last.count(j.id)) now[j.id] = last[j.id], ++m.held_values;
    for (const auto& [j, a] : now) last[j] = a;
    if (now.size() < rig.joints.size()) {
      ++m.skipped_frames;
    } else {
      m.frames.push_back({*t, now, posed(rig, body, now)});
    }
    now.clear();
  };
  for (const AngleRow& r : read_angles(path)) {
    const Joint* j = rig.find_joint(r.joint);
    if (!j)
      fail(path, r.line, "joint",
           "unknown joint '" + r.joint + "' (not in " + std::filesystem::path(rig.source).filename().string() + ")");
    if (t && r.t_s < *t) fail(path, r.line, "t_s", "time goes back");
    if (!t || r.t_s != *t) close_frame(), t = r.t_s;
    if (now.count(r.joint)) fail(path, r.line, "joint", "a second row of joint '" + r.joint + "' at the same t_s");
    if (j->dof == 2 && !r.phi_deg) fail(path, r.line, "phi_deg", "missing for the 2-DoF joint '" + r.joint + "'");
    now[r.joint] = {r.theta_deg, j->dof == 2 ? *r.phi_deg : 0.0};
  }
  close_frame();
  return m;
}

Motion from_skeleton(const Body& body, const std::string& path) {
  std::vector<std::string> ids;
  for (const auto& s : body.segments) ids.push_back(s.id);
  Motion m;
  for (auto& f : read_skeleton(path, &ids)) m.frames.push_back({f.t_s, body.joint_angles(f.segments), std::move(f.segments)});
  return m;
}

}  // namespace

Motion read_motion(const Rig& rig, const Body& body, const std::string& path) {
  const std::vector<std::string> header = CsvReader(path).header();
  const bool skeleton = std::find(header.begin(), header.end(), "segment") != header.end();
  Motion m = skeleton ? from_skeleton(body, path) : from_angles(rig, body, path);
  if (m.frames.empty()) fail(path, 0, "", "no frame with every joint of the rig");
  return m;
}

double frame_time(const Motion& m, const std::string& path) {
  if (m.frames.size() < 2) return 0.0;
  const double ft = (m.frames.back().t_s - m.frames.front().t_s) / static_cast<double>(m.frames.size() - 1);
  for (size_t i = 1; i < m.frames.size(); ++i) {
    const double dt = m.frames[i].t_s - m.frames[i - 1].t_s;
    if (std::abs(dt - ft) > 0.01 * ft)
      fail(path, 0, "t_s", "frames at " + std::to_string(m.frames[i - 1].t_s) + " s and " +
                               std::to_string(m.frames[i].t_s) + " s are " + std::to_string(dt) +
                               " s apart, not the frame time " + std::to_string(ft) + " s: the format needs evenly spaced frames");
  }
  return ft;
}

}  // namespace magdot::exporting
