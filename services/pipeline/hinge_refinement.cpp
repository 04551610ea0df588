#include "pipeline/hinge_refinement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>

namespace magdot::pipeline {
namespace {

constexpr int kParameters = 8;
using Point = Eigen::Matrix<double, kParameters, 1>;
// The simplex's first steps: a tilt of 0.3° of either axis, 0.3 mm of
// either point across its axis (the poses' fit's own uncertainty, a few
// times over).
constexpr double kTiltStep_rad = 0.005, kShiftStep_mm = 0.3;
constexpr int kMaxEvaluations = 400;
constexpr double kChi2Tolerance = 0.05;

// The kinematics at x: the S1 axis tilted by x0, x1 across it; the S2 axis
// by x2, x3 (zero_R turned so that it still meets the S1 axis); the points
// on them moved across their axes by x4, x5 (S1) and x6, x7 (S2), mm.
JointKinematics at(const JointKinematics& k, const Point& x) {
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

}  // namespace

HingeRefinement refine_hinge(const Rig& rig, const Joint& joint, const JointKinematics& start,
                             const std::vector<ReadingPair>& frames,
                             const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& reference) {
  HingeRefinement out;
  auto chi2 = [&](const Point& x) {
    ++out.evaluations;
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
  // Nelder–Mead (reflection 1, expansion 2, contraction ½, shrink ½).
  std::array<Point, kParameters + 1> v;
  std::array<double, kParameters + 1> f;
  v[0].setZero();
  for (int i = 0; i < kParameters; ++i) {
    v[i + 1] = v[0];
    v[i + 1](i) = i < 4 ? kTiltStep_rad : kShiftStep_mm;
  }
  for (int i = 0; i <= kParameters; ++i) f[i] = chi2(v[i]);
  out.chi2_before = f[0];
  std::array<int, kParameters + 1> order;
  while (out.evaluations < kMaxEvaluations) {
    for (int i = 0; i <= kParameters; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
    const int best = order[0], worst = order[kParameters], second = order[kParameters - 1];
    if (f[worst] - f[best] < kChi2Tolerance) break;
    Point centroid = Point::Zero();
    for (int i = 0; i < kParameters; ++i) centroid += v[order[i]] / kParameters;
    const Point r = centroid + (centroid - v[worst]);
    const double fr = chi2(r);
    if (fr < f[best]) {
      const Point e = centroid + 2.0 * (centroid - v[worst]);
      const double fe = chi2(e);
      if (fe < fr) v[worst] = e, f[worst] = fe;
      else v[worst] = r, f[worst] = fr;
    } else if (fr < f[second]) {
      v[worst] = r, f[worst] = fr;
    } else {
      const Point c = centroid + 0.5 * (v[worst] - centroid);
      const double fc = chi2(c);
      if (fc < f[worst]) {
        v[worst] = c, f[worst] = fc;
      } else {
        for (int i = 0; i <= kParameters; ++i)
          if (i != best) v[i] = v[best] + 0.5 * (v[i] - v[best]), f[i] = chi2(v[i]);
      }
    }
  }
  const int best = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
  out.model = at(start, v[best]);
  out.chi2_after = f[best];
  return out;
}

}  // namespace magdot::pipeline
