#pragma once
// The one set of Ceres options both solves start from (the localiser's and
// the joint tracker's): tiny, well-conditioned systems; and how a per-frame
// solve stops, for either of its solvers.
#include <ceres/solver.h>

#include "tracking/levenberg_marquardt.h"

namespace magdot::tracking {

struct StopRules {
  int max_iterations;
  double function_tolerance;   // relative fall of the cost
  double parameter_tolerance;  // relative size of a step
};

inline ceres::Solver::Options small_problem_options(int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.max_num_iterations = max_iterations;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  return so;
}

inline ceres::Solver::Options small_problem_options(const StopRules& stop) {
  ceres::Solver::Options so = small_problem_options(stop.max_iterations);
  so.function_tolerance = stop.function_tolerance;
  so.parameter_tolerance = stop.parameter_tolerance;
  return so;
}

inline LmOptions lm_options(const StopRules& stop) {
  LmOptions lm;
  lm.max_iterations = stop.max_iterations;
  lm.function_tolerance = stop.function_tolerance;
  lm.parameter_tolerance = stop.parameter_tolerance;
  return lm;
}

}  // namespace magdot::tracking
