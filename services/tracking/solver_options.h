#pragma once
// The one set of Ceres options both solves start from (the localiser's and
// the joint tracker's): tiny, well-conditioned systems.
#include <ceres/solver.h>

namespace magdot::tracking {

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

}  // namespace magdot::tracking
