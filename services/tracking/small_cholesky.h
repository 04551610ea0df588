#pragma once
// Cholesky factorisation, solve and inverse of the small symmetric positive
// definite matrices of the per-frame solves and the bound (8 × 8 to 12 × 12),
// in plain loops: at these sizes Eigen's LLT and LDLT run their blocked,
// dynamic-size kernels, which cost several times the arithmetic.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace magdot::tracking {

// The factors are kept as U = Lᵀ, upper (A = Uᵀ U), so that every inner
// loop runs down a column: contiguous in Eigen's column-major storage.

// A = Uᵀ U: U in the upper triangle of `U` (the lower is left as it was).
// False when a pivot is not positive, or not above `relative_floor` times
// A's largest diagonal entry: a direction A does not see.
template <typename Matrix>
bool cholesky(const Matrix& A, Matrix& U, double relative_floor = 0.0) {
  const long n = A.rows();
  U = A;
  const double floor = relative_floor * A.diagonal().maxCoeff();
  for (long j = 0; j < n; ++j) {
    const double* uj = &U(0, j);
    double d = U(j, j);
    for (long k = 0; k < j; ++k) d -= uj[k] * uj[k];
    if (!(d > floor) || !(d > 0)) return false;
    const double ujj = std::sqrt(d);
    U(j, j) = ujj;
    for (long i = j + 1; i < n; ++i) {
      const double* ui = &U(0, i);
      double v = ui[j];
      for (long k = 0; k < j; ++k) v -= uj[k] * ui[k];
      U(j, i) = v / ujj;
    }
  }
  return true;
}

// x = A⁻¹ b from A's factor U.
template <typename Matrix, typename Vector>
void cholesky_solve(const Matrix& U, const Vector& b, Vector& x) {
  const long n = U.rows();
  x = b;
  for (long i = 0; i < n; ++i) {  // Uᵀ y = b
    const double* ui = &U(0, i);
    double v = x[i];
    for (long k = 0; k < i; ++k) v -= ui[k] * x[k];
    x[i] = v / ui[i];
  }
  for (long i = n - 1; i >= 0; --i) {  // U x = y
    double v = x[i];
    for (long k = i + 1; k < n; ++k) v -= U(i, k) * x[k];
    x[i] = v / U(i, i);
  }
}

// A⁻¹ = U⁻¹ U⁻ᵀ from A's factor U: W = U⁻ᵀ (lower) by forward
// substitution, then A⁻¹ = Wᵀ W over the lower triangle.
template <typename Matrix>
void cholesky_inverse(const Matrix& U, Matrix& inverse) {
  const long n = U.rows();
  Matrix W = Matrix::Zero(n, n);
  for (long j = 0; j < n; ++j) {
    double* wj = &W(0, j);
    wj[j] = 1.0 / U(j, j);
    for (long i = j + 1; i < n; ++i) {
      const double* ui = &U(0, i);
      double v = 0;
      for (long k = j; k < i; ++k) v -= ui[k] * wj[k];
      wj[i] = v / ui[i];
    }
  }
  inverse.resize(n, n);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j <= i; ++j) {
      const double *wi = &W(0, i), *wj = &W(0, j);
      double v = 0;
      for (long k = i; k < n; ++k) v += wi[k] * wj[k];
      inverse(i, j) = inverse(j, i) = v;
    }
}

}  // namespace magdot::tracking
