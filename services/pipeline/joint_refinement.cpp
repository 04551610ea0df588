#include "pipeline/joint_refinement.h"

#include <type_traits>

#include "common/nelder_mead.h"

namespace magdot::pipeline {
namespace {

using Point = JointKinematics::Moves;
constexpr int kParameters = Point::RowsAtCompileTime;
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

}  // namespace

JointRefinement refine_joint(const Rig& rig, const Joint& joint, const JointKinematics& start,
                             const std::vector<ReadingPair>& frames,
                             const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& reference) {
  JointRefinement out;
  auto chi2 = [&](const Point& x) {
    tracking::JointTracker tracker(rig, joint, tracking::Method::kJoint);
    if (reference) tracker.set_background_reference(reference->first, reference->second);
    tracker.set_kinematics(start.moved(x));
    double sum = 0.0;
    for (const auto& [p, d] : frames) {
      const auto e = tracker.update(p, d);
      // An unsolved frame counts as the worst any frame reached: a candidate
      // does not gain by losing frames.
      sum += e ? e->chi2_per_dof : 1e3;
    }
    return sum;
  };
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
    out.model = start.moved(padded(r.x));
    out.chi2_before = r.cost_start;
    out.chi2_after = r.cost;
    out.evaluations = r.evaluations;
  };
  if (start.moves() == 6)
    search(std::integral_constant<int, 6>{});
  else
    search(std::integral_constant<int, kParameters>{});
  return out;
}

}  // namespace magdot::pipeline
