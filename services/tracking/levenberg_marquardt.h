#pragma once
// A fixed-size Levenberg–Marquardt for the per-frame solves: N parameters
// (N ≤ 12), the normal equations accumulated reading by reading, Eigen
// fixed-size matrices throughout, so a warm frame's solve allocates nothing
// and spends its time on arithmetic. Its trust-region steps and stopping
// rules are Ceres' (Levenberg–Marquardt strategy, DENSE_NORMAL_CHOLESKY), so
// the two reach the same minimum (tests/tracking/levenberg_marquardt_test.cpp
// checks them against each other to 1e-9). Ceres stays for calibration and
// for the global start.
//
// A problem P holds its own state and provides
//   double evaluate(const Vector<N>& delta, Matrix<N,N>* H, Vector<N>* g)
//       the cost ½Σr² at state ⊞ delta (∞ when not finite), and there, when
//       asked, H = JᵀJ and g = Jᵀr
//   void step(const Vector<N>& delta)     state ⊞= delta
//   double norm()                         |x|, for the parameter tolerance
// A step's cost and the linearisation for the next are one pass over the
// readings: a warm frame's steps are almost always taken. A last step whose
// predicted fall is below the function tolerance is taken without a pass.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "tracking/small_cholesky.h"

namespace magdot::tracking {

struct LmOptions {
  int max_iterations = 30;
  double function_tolerance = 1e-8;   // stop when the cost falls by less than this, relatively
  double parameter_tolerance = 1e-8;  // stop when |δ| ≤ tol · (|x| + tol)
  double gradient_tolerance = 1e-10;  // stop when max |Jᵀr| ≤ tol
};

struct LmSummary {
  double cost = 0.0;   // ½Σr² at the solution
  int iterations = 0;  // steps tried
  bool converged = false;
};

template <int N, typename Problem>
LmSummary levenberg_marquardt(Problem& problem, const LmOptions& o, Eigen::Matrix<double, N, N>* information) {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  // Ceres' defaults: the first trust region, and the bounds of the diagonal
  // that scales the damping.
  constexpr double kInitialRadius = 1e4, kMaxRadius = 1e16, kMinDiagonal = 1e-6, kMaxDiagonal = 1e32;
  constexpr double kMinRelativeDecrease = 1e-3;
  Matrix H, H_next;
  Vector g, g_next;
  LmSummary s;
  s.cost = problem.evaluate(Vector::Zero(), &H, &g);
  double radius = kInitialRadius, decrease = 2.0;
  while (std::isfinite(s.cost) && s.iterations < o.max_iterations) {
    if (g.template lpNorm<Eigen::Infinity>() <= o.gradient_tolerance) {
      s.converged = true;
      break;
    }
    Matrix A = H, L;
    A.diagonal() += H.diagonal().cwiseMax(kMinDiagonal).cwiseMin(kMaxDiagonal) / radius;
    Vector delta = Vector::Zero();
    const bool factored = cholesky(A, L);
    if (factored) cholesky_solve(L, Vector(-g), delta);
    ++s.iterations;
    const bool solved = factored && delta.allFinite();
    if (solved && delta.norm() <= o.parameter_tolerance * (problem.norm() + o.parameter_tolerance)) {
      s.converged = true;
      break;
    }
    // The cost's fall predicted by the linear model, and the one found.
    const double predicted = solved ? -(g.dot(delta) + 0.5 * delta.dot(H.lazyProduct(delta))) : 0.0;
    if (solved && predicted >= 0 && predicted <= o.function_tolerance * s.cost && s.iterations > 1) {
      // The model expects a fall below the function tolerance: the step Ceres
      // would take and stop after. It is taken without another pass over the
      // readings (its cost is the model's to second order; H stays the last).
      problem.step(delta);
      s.cost -= predicted;
      s.converged = true;
      break;
    }
    const double cost = solved ? problem.evaluate(delta, &H_next, &g_next) : INFINITY;
    const double rho = (s.cost - cost) / predicted;
    if (!(predicted > 0 && std::isfinite(cost) && rho > kMinRelativeDecrease)) {
      radius /= decrease;
      decrease *= 2.0;
      continue;
    }
    problem.step(delta);
    const double before = s.cost;
    s.cost = cost;
    H = H_next;
    g = g_next;
    radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
    decrease = 2.0;
    if (before - s.cost <= o.function_tolerance * before) {
      s.converged = true;
      break;
    }
  }
  if (information) *information = H;
  return s;
}

}  // namespace magdot::tracking
