#include "export/bvh.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

namespace magdot::exporting {
namespace {

// A segment origin that stays within this of its offset in every frame is
// taken to hold it: a recorded skeleton is written to 0.001 mm.
constexpr double kOffsetTolerance_mm = 0.01;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", std::abs(v) < 5e-7 ? 0.0 : v);  // no "-0.000000"
  return b;
}

// The child's pose in its parent in one frame.
Pose local(const Body& body, size_t i, const MotionFrame& f) {
  const BodySegment& s = body.segments[i];
  const Pose& world = f.segments.at(s.id);
  if (s.parent < 0) return world;
  return f.segments.at(body.segments[static_cast<size_t>(s.parent)].id).inverse() * world;
}

}  // namespace

std::string bvh(const Body& body, const Motion& m, double frame_time_s) {
  const size_t n = body.segments.size();
  // Position channels where the offset does not hold in every frame.
  std::vector<bool> moves(n, false);
  moves[0] = true;
  for (size_t i = 1; i < n; ++i)
    for (const auto& f : m.frames)
      if ((local(body, i, f).t - body.segments[i].rest_in_parent.t).norm() > kOffsetTolerance_mm) {
        moves[i] = true;
        break;
      }
  std::vector<std::vector<size_t>> children(n);
  for (size_t i = 1; i < n; ++i) children[static_cast<size_t>(body.segments[i].parent)].push_back(i);

  std::ostringstream o;
  o << "HIERARCHY\n";
  std::vector<size_t> order;  // the hierarchy's order, which the motion lines follow
  std::function<void(size_t, int)> write = [&](size_t i, int depth) {
    const std::string in(static_cast<size_t>(depth), '\t');
    const Eigen::Vector3d off = i == 0 ? Eigen::Vector3d::Zero() : body.segments[i].rest_in_parent.t;
    o << in << (i == 0 ? "ROOT " : "JOINT ") << body.segments[i].id << "\n" << in << "{\n";
    o << in << "\tOFFSET " << num(off.x()) << " " << num(off.y()) << " " << num(off.z()) << "\n";
    o << in << "\tCHANNELS " << (moves[i] ? "6 Xposition Yposition Zposition " : "3 ")
      << "Zrotation Yrotation Xrotation\n";
    order.push_back(i);
    for (size_t c : children[i]) write(c, depth + 1);
    if (children[i].empty())
      o << in << "\tEnd Site\n" << in << "\t{\n" << in << "\t\tOFFSET 0.000000 0.000000 0.000000\n" << in << "\t}\n";
    o << in << "}\n";
  };
  write(0, 0);
  o << "MOTION\nFrames: " << m.frames.size() << "\nFrame Time: " << num(frame_time_s) << "\n";
  for (const auto& f : m.frames) {
    bool first = true;
    for (size_t i : order) {
      const Pose p = local(body, i, f);
      const Eigen::Vector3d rpy = rpy_deg(p.R);
      if (moves[i]) {
        const Eigen::Vector3d t = i == 0 ? p.t : Eigen::Vector3d(p.t - body.segments[i].rest_in_parent.t);
        for (int k = 0; k < 3; ++k) o << (first ? "" : " ") << num(t[k]), first = false;
      }
      o << (first ? "" : " ") << num(rpy.z()) << " " << num(rpy.y()) << " " << num(rpy.x());
      first = false;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace magdot::exporting
