#include "pipeline/joint_refinement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <type_traits>

#include "common/nelder_mead.h"

namespace magdot::pipeline {
namespace {

constexpr int kParameters = 8;
using Point = Eigen::Matrix<double, kParameters, 1>;
// The simplex's first steps: a tilt of 0.3° of either axis, 0.3 mm of
// a point (the poses' fit's own uncertainty, a few times over), 0.01 of a
// skin turn.
constexpr double kTiltStep_rad = 0.005, kShiftStep_mm = 0.3, kSkinTurnStep = 0.01;
// The cost is Σ χ²/dof over the frames: a 1σ move of one parameter raises
// the window's χ² by 1, so this sum by about 1/dof, some 0.02 for a frame
// pair's 50-odd degrees of freedom. The simplex stops at a tenth of that (at
// 0.05 it stopped some 2σ short: the shoulder's smoother with fitted
// magnets on shoulder_random_real_skin 0.41°/0.52°, now 0.33°/0.35°).
constexpr int kMaxEvaluations = 4000;
constexpr double kChi2Tolerance = 0.002;

// A hinge's kinematics at x: the S1 axis tilted by x0, x1 across it; the S2
// axis by x2, x3 (zero_R turned so that it still meets the S1 axis); the
// points on them moved across their axes by x4, x5 (S1) and x6, x7 (S2),
// mm.
JointKinematics hinge_at(const JointKinematics& k, const Point& x) {
  const Eigen::Vector3d a0 = k.axis_s1, b0 = k.zero_R.transpose() * a0;
  const Eigen::Vector3d e1 = a0.unitOrthogonal(), e2 = a0.cross(e1);
  const Eigen::Vector3d f1 = b0.unitOrthogonal(), f2 = b0.cross(f1);
  JointKinematics m = k;
  m.axis_s1 = (a0 + x(0) * e1 + x(1) * e2).normalized();
  const Eigen::Vector3d b = (b0 + x(2) * f1 + x(3) * f2).normalized();
  m.zero_R = Eigen::Quaterniond::FromTwoVectors(k.zero_R * b, m.axis_s1).toRotationMatrix() * k.zero_R;
  m.centre_s1_mm = k.centre_s1_mm + x(4) * e1 + x(5) * e2;
  m.centre_s2_mm = k.centre_s2_mm + x(6) * f1 + x(7) * f2;
  return m;
}

// A ball joint's at x: its centre moved by x0..x2 in S1 and x3..x5 in S2
// (mm); its skin turn's vector by x6, x7 across the limb (per radian).
JointKinematics ball_at(const JointKinematics& k, const Point& x) {
  JointKinematics m = k;
  m.centre_s1_mm = k.centre_s1_mm + x.segment<3>(0);
  m.centre_s2_mm = k.centre_s2_mm + x.segment<3>(3);
  if (k.skin_turn != 0.0) {
    const Eigen::Vector3d turn = k.skin_turn * k.skin_axis_s2 + k.across_limb() * x.segment<2>(6);
    m.skin_turn = std::min(turn.norm(), kMaxSkinTurn);
    if (m.skin_turn > 0.0) m.skin_axis_s2 = turn.normalized();
  }
  return m;
}

JointKinematics at(const JointKinematics& k, const Point& x) { return k.dof == 1 ? hinge_at(k, x) : ball_at(k, x); }

}  // namespace

JointRefinement refine_joint(const Rig& rig, const Joint& joint, const JointKinematics& start,
                             const std::vector<ReadingPair>& frames,
                             const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& reference) {
  JointRefinement out;
  auto chi2 = [&](const Point& x) {
    tracking::JointTracker tracker(rig, joint, tracking::Method::kJoint);
    if (reference) tracker.set_background_reference(reference->first, reference->second);
    tracker.set_kinematics(at(start, x));
    double sum = 0.0;
    for (const auto& [p, d] : frames) {
      const auto e = tracker.update(p, d);
      // An unsolved frame counts as the worst any frame reached: a candidate
      // does not gain by losing frames.
      sum += e ? e->chi2_per_dof : 1e3;
    }
    return sum;
  };
  // A ball joint without a skin turn keeps none: it has six parameters.
  const auto search = [&](auto dims) {
    constexpr int n = decltype(dims)::value;
    using Sub = Eigen::Matrix<double, n, 1>;
    Sub step;
    for (int i = 0; i < n; ++i)
      step(i) = start.dof == 1 ? (i < 4 ? kTiltStep_rad : kShiftStep_mm) : (i < 6 ? kShiftStep_mm : kSkinTurnStep);
    auto padded = [](const Sub& x) {
      Point p = Point::Zero();
      p.template head<n>() = x;
      return p;
    };
    const SimplexResult<n> r = nelder_mead<n>([&](const Sub& x) { return chi2(padded(x)); }, Sub::Zero(), step,
                                              kChi2Tolerance, kMaxEvaluations);
    out.model = at(start, padded(r.x));
    out.chi2_before = r.cost_start;
    out.chi2_after = r.cost;
    out.evaluations = r.evaluations;
  };
  if (start.dof == 2 && start.skin_turn == 0.0)
    search(std::integral_constant<int, 6>{});
  else
    search(std::integral_constant<int, kParameters>{});
  return out;
}

}  // namespace magdot::pipeline
