#pragma once
// Nelder–Mead's simplex search (reflection 1, expansion 2, contraction ½,
// shrink ½) for the few-parameter fits of calibration whose cost is itself
// a set of solves, with no derivative to hand: a hinge's kinematics refined
// on the readings, a ball joint's skin turn.
#include <Eigen/Core>
#include <algorithm>
#include <array>

namespace magdot {

template <int N>
struct SimplexResult {
  Eigen::Matrix<double, N, 1> x;
  double cost_start = 0.0, cost = 0.0;  // at the start and at x
  int evaluations = 0;
};

// From `start`, the first steps `step` along each parameter; stops when the
// simplex's costs lie within `tolerance` of each other or after
// `max_evaluations`.
template <int N, typename Cost>
SimplexResult<N> nelder_mead(Cost&& cost, const Eigen::Matrix<double, N, 1>& start,
                             const Eigen::Matrix<double, N, 1>& step, double tolerance, int max_evaluations) {
  using Point = Eigen::Matrix<double, N, 1>;
  SimplexResult<N> out;
  auto f_at = [&](const Point& x) {
    ++out.evaluations;
    return cost(x);
  };
  std::array<Point, N + 1> v;
  std::array<double, N + 1> f;
  v[0] = start;
  for (int i = 0; i < N; ++i) {
    v[i + 1] = start;
    v[i + 1](i) += step(i);
  }
  for (int i = 0; i <= N; ++i) f[i] = f_at(v[i]);
  out.cost_start = f[0];
  std::array<int, N + 1> order;
  while (out.evaluations < max_evaluations) {
    for (int i = 0; i <= N; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
    const int best = order[0], worst = order[N], second = order[N - 1];
    if (f[worst] - f[best] < tolerance) break;
    Point centroid = Point::Zero();
    for (int i = 0; i < N; ++i) centroid += v[order[i]] / N;
    const Point r = centroid + (centroid - v[worst]);
    const double fr = f_at(r);
    if (fr < f[best]) {
      const Point e = centroid + 2.0 * (centroid - v[worst]);
      const double fe = f_at(e);
      if (fe < fr) v[worst] = e, f[worst] = fe;
      else v[worst] = r, f[worst] = fr;
    } else if (fr < f[second]) {
      v[worst] = r, f[worst] = fr;
    } else {
      const Point c = centroid + 0.5 * (v[worst] - centroid);
      const double fc = f_at(c);
      if (fc < f[worst]) {
        v[worst] = c, f[worst] = fc;
      } else {
        for (int i = 0; i <= N; ++i)
          if (i != best) v[i] = v[best] + 0.5 * (v[i] - v[best]), f[i] = f_at(v[i]);
      }
    }
  }
  const int best = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
  out.x = v[best];
  out.cost = f[best];
  return out;
}

}  // namespace magdot
