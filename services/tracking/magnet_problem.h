#pragma once
// The localiser's refinement (Eq. 13) as a fixed-size problem for
// levenberg_marquardt.h: the magnet's position, its moment and the uniform
// background from one unit's weighted readings (MagnetResidual's cost,
// reading by reading the same arithmetic). With the moment's size fixed, the
// direction lives on the sphere: two tangent parameters, moved along great
// circles (N = 8); with it free, the moment vector itself (N = 9).
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "tracking/magnet_residual.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

template <bool kFixedMoment>
class MagnetProblem {
 public:
  static constexpr int kParams = kFixedMoment ? 8 : 9;
  static constexpr int kMoment = kFixedMoment ? 2 : 3;  // the moment's parameters
  using Matrix = Eigen::Matrix<double, kParams, kParams>;
  using Vector = Eigen::Matrix<double, kParams, 1>;

  // `u`: the direction (fixed moment, |u| = 1, the moment u · scale) or the
  // moment (free, scale 1). `readings` must outlive the problem.
  MagnetProblem(const std::vector<WeightedReading>& readings, double scale, double octupole_mm2,
                const Eigen::Vector3d& p_mm, const Eigen::Vector3d& u, const Eigen::Vector3d& g)
      : readings_(&readings), scale_(scale), octupole_(octupole_mm2), p_(p_mm), u_(u), g_(g) {
    if constexpr (kFixedMoment) tangent();
  }

  double evaluate(const Vector& delta, Matrix* H, Vector* grad) const {
    const Eigen::Vector3d p = p_ + delta.template head<3>(), g = g_ + delta.template tail<3>();
    const Eigen::Vector3d u = moved(delta);
    // The tangent basis at the moved direction (the state's own at δ = 0).
    Eigen::Matrix<double, 3, 2> basis = basis_;
    if constexpr (kFixedMoment)
      if (H && delta.template segment<2>(3).squaredNorm() > 0) basis = tangent_basis(u);
    if (H) H->setZero();
    if (grad) grad->setZero();
    double sum = 0.0;
    constexpr int kPose = 3 + kMoment;  // position and moment; then the background, whose Jacobian is diag(1/σ)
    Eigen::Matrix3d Jp, Jm;
    Eigen::Matrix<double, 3, kPose> A;
    for (const WeightedReading& r : *readings_) {
      const Eigen::Vector3d res =
          weighted_magnet_residual(r, p, scale_ * u, octupole_, g, H ? &Jp : nullptr, H ? &Jm : nullptr);
      sum += res.squaredNorm();
      if (!H) continue;
      A.template leftCols<3>() = Jp;
      if constexpr (kFixedMoment)
        A.template rightCols<2>().noalias() = scale_ * Jm * basis;
      else
        A.template rightCols<3>() = Jm;
      // Coefficient-wise products: at these sizes Eigen's blocked GEMM only costs.
      H->template topLeftCorner<kPose, kPose>().noalias() += A.transpose().lazyProduct(A);
      const Eigen::Matrix<double, kPose, 3> AW = A.transpose() * r.inv_sigma.asDiagonal();
      H->template topRightCorner<kPose, 3>() += AW;
      H->template bottomLeftCorner<3, kPose>() += AW.transpose();
      H->template bottomRightCorner<3, 3>().diagonal() += r.inv_sigma.cwiseAbs2();
      grad->template head<kPose>().noalias() += A.transpose().lazyProduct(res);
      grad->template tail<3>() += r.inv_sigma.cwiseProduct(res);
    }
    return std::isfinite(sum) ? 0.5 * sum : INFINITY;
  }

  // At the state itself.
  double linearize(Matrix& H, Vector& grad) const { return evaluate(Vector::Zero(), &H, &grad); }

  // Moved to a solution found elsewhere (the Ceres solve); `u` as passed
  // to the constructor.
  void set_state(const Eigen::Vector3d& p_mm, const Eigen::Vector3d& u, const Eigen::Vector3d& g) {
    p_ = p_mm;
    u_ = u;
    g_ = g;
    if constexpr (kFixedMoment) tangent();
  }

  void step(const Vector& delta) {
    p_ += delta.template head<3>();
    g_ += delta.template tail<3>();
    u_ = moved(delta);
    if constexpr (kFixedMoment) tangent();
  }

  double norm() const { return std::sqrt(p_.squaredNorm() + u_.squaredNorm() + g_.squaredNorm()); }

  const Eigen::Vector3d& position() const { return p_; }
  const Eigen::Vector3d& moment() const { return u_; }  // as passed: the direction (fixed) or the moment
  const Eigen::Vector3d& background() const { return g_; }

  // An orthonormal basis of the plane tangent to the sphere at u (|u| = 1):
  // the one the fixed moment's two parameters are taken in.
  static Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& u) {
    const Eigen::Vector3d a = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    Eigen::Matrix<double, 3, 2> b;
    b.col(0) = u.cross(a).normalized();
    b.col(1) = u.cross(b.col(0));
    return b;
  }
 private:
  Eigen::Vector3d moved(const Vector& delta) const {
    if constexpr (kFixedMoment) {
      // exp map of the sphere: along the great circle through u in direction v.
      const Eigen::Vector3d v = basis_ * delta.template segment<2>(3);
      const double a = v.norm();
      return a > 0 ? Eigen::Vector3d(std::cos(a) * u_ + std::sin(a) / a * v) : u_;
    } else {
      return u_ + delta.template segment<3>(3);
    }
  }

  void tangent() {
    u_.normalize();
    basis_ = tangent_basis(u_);
  }

  const std::vector<WeightedReading>* readings_;
  double scale_;
  double octupole_;
  Eigen::Vector3d p_, u_, g_;
  Eigen::Matrix<double, 3, 2> basis_ = Eigen::Matrix<double, 3, 2>::Zero();
};

}  // namespace magdot::tracking
