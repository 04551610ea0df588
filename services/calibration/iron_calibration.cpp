#include "calibration/iron_calibration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "calibration/frame_corrector.h"
#include "common/error.h"
#include "common/recording.h"

namespace magdot::calibration {
namespace {

// Rows of the linear ellipsoid model x² a + y² b + z² c + 2xy d + 2xz e +
// 2yz f + 2x g + 2y h + 2z i = 1, in coordinates centred on the mean so
// that the normal equations stay well conditioned.
struct EllipsoidFit {
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> b = Eigen::Matrix<double, 9, 1>::Zero();
};

Eigen::Matrix<double, 9, 1> row(const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 9, 1> r;
  r << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), 2 * p.x() * p.y(), 2 * p.x() * p.z(), 2 * p.y() * p.z(),
      2 * p.x(), 2 * p.y(), 2 * p.z();
  return r;
}

// Each sphere map S leaves its sensor's gain G as S·G = λ R, a scale and a
// rotation that no sphere shows. All of a unit's sensors read the one uniform
// field b in a frame, so each sensor's u = S (x − c) is λ b with its own λ:
// alternately the field as the other sensors see it (their u / λ, weighted
// by 1/σ², so that the quiet sensors set it) and each λ fitted to it by least
// squares, the λ held to a mean of 1 weighted so too (the array's scale is its
// average sensor's). The turn R is left: 300 s of the Earth's field fix it
// to 0.1° or so a sensor, about as far as a sensor's own is off, and fitting
// it anyway cost shoulder_random (seed 1, exact sensors) 0.16° in θ; the
// joint calibration's magnets' fit finds it (tracking/sensor_turn_residual.h).
// Returns each λ.
constexpr int kMaxAlignIterations = 100;
constexpr double kAlignTolerance = 1e-12;
// A sensor's gain lies within a few percent of its neighbours': a λ beyond
// these means the sensors did not read one turning field.
constexpr double kMinArrayScale = 0.8, kMaxArrayScale = 1.25;
template <typename Frames>
std::vector<double> array_scales(const Frames& frames, const std::vector<Eigen::Matrix3d>& soft,
                                 const std::vector<Eigen::Vector3d>& hard) {
  const size_t n = soft.size();
  // Every frame of two sensors or more, its readings on their spheres (u) and
  // their weights: the same in every iteration.
  struct Mapped {
    int sensor;
    Eigen::Vector3d u;
    double w;
  };
  std::vector<std::vector<Mapped>> mapped;
  std::vector<double> precision(n, 0.0);
  for (const auto& f : frames) {
    if (f.size() < 2) continue;
    auto& m = mapped.emplace_back();
    for (const auto& r : f) {
      m.push_back({r.sensor, soft[r.sensor] * (r.b_uT - hard[r.sensor]), 1.0 / (r.sigma_uT * r.sigma_uT)});
      precision[r.sensor] += m.back().w;
    }
  }
  double total = 0.0;
  for (const double p : precision) total += p;
  std::vector<double> scale(n, 1.0), fitted(n), ub(n), bb(n);
  for (int it = 0; it < kMaxAlignIterations; ++it) {
    std::fill(ub.begin(), ub.end(), 0.0);
    std::fill(bb.begin(), bb.end(), 0.0);
    for (const auto& f : mapped) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double weight = 0.0;
      for (const Mapped& r : f) {
        sum += r.w / scale[r.sensor] * r.u;
        weight += r.w;
      }
      for (const Mapped& r : f) {
        // The others' field: not this sensor's own noise.
        const Eigen::Vector3d b = (sum - r.w / scale[r.sensor] * r.u) / (weight - r.w);
        ub[r.sensor] += r.u.dot(b);
        bb[r.sensor] += b.squaredNorm();
      }
    }
    double mean = 0.0;
    for (size_t s = 0; s < n; ++s) {
      fitted[s] = ub[s] / bb[s];
      mean += precision[s] * fitted[s];
    }
    mean /= total;
    double change = 0.0;
    for (size_t s = 0; s < n; ++s) {
      const double next = fitted[s] / mean;
      change = std::max(change, std::abs(next - scale[s]));
      scale[s] = next;
    }
    if (change < kAlignTolerance) break;
  }
  return scale;
}

}  // namespace

IronFit::IronFit(const Rig& rig, const Calibration& cal)
    : rig_(rig), thermal_only_(cal), thermal_(rig, &thermal_only_), noise_(rig, nullptr) {
  for (auto& [id, u] : thermal_only_.units) u.bias_uT.reset(), u.soft_iron.reset();
}

void IronFit::add(const UnitFrame& raw) {
  UnitFrame f = raw;
  if (thermal_only_.units.count(f.unit))
    thermal_.apply(f);
  else
    noise_.apply(f);
  auto& together = frames_[f.unit].emplace_back();
  for (const auto& r : f.readings) together.push_back({static_cast<int>(r.sensor), r.b_uT, r.sigma_uT});
}

void IronFit::finish(Calibration& cal, const std::string& source) const {
  if (frames_.empty()) fail(source, 0, "", "no frames in the iron source");
  for (const auto& [unit, frames] : frames_) {
    std::vector<std::vector<Eigen::Vector3d>> uf(rig_.find_unit(unit)->sensors_mm.size());
    for (const auto& f : frames)
      for (const Seen& r : f) uf[r.sensor].push_back(r.b_uT);
    std::vector<Eigen::Matrix3d> soft(uf.size());
    std::vector<Eigen::Vector3d> hard(uf.size());
    double sum2 = 0;
    long n = 0;
    for (size_t s = 0; s < uf.size(); ++s) {
      const std::vector<Eigen::Vector3d>& points = uf[s];
      EllipsoidFit fit;
      if (points.size() < 30)
        fail(source, 0, "unit " + unit, "sensor " + std::to_string(s) + " has too few readings for an iron fit");
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : points) mean += p;
      mean /= points.size();
      // Scale to a unit-sized cloud for conditioning.
      double scale = 0;
      for (const auto& p : points) scale = std::max(scale, (p - mean).norm());
      if (!(scale > 0)) fail(source, 0, "unit " + unit, "readings do not change: the unit was not turned");
      for (const auto& p : points) {
        const auto r = row((p - mean) / scale);
        fit.A += r * r.transpose();
        fit.b += r;
      }
      const Eigen::Matrix<double, 9, 1> w = fit.A.ldlt().solve(fit.b);
      Eigen::Matrix3d Q;
      Q << w[0], w[3], w[4], w[3], w[1], w[5], w[4], w[5], w[2];
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Q);
      if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0)
        fail(source, 0, "unit " + unit,
             "sensor " + std::to_string(s) + ": readings do not lie on an ellipsoid (turn the unit through all directions)");
      const Eigen::Vector3d centre_n = -Q.ldlt().solve(w.tail<3>());
      // (x − c)ᵀ Q (x − c) = 1 + cᵀ Q c in the scaled coordinates.
      const double k = 1.0 + centre_n.dot(Q * centre_n);
      const Eigen::Matrix3d M = Q / k;
      const double spread = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
      if (spread > 4.0)
        fail(source, 0, "unit " + unit,
             "sensor " + std::to_string(s) + ": the fitted ellipsoid is implausibly flat (axis ratio " +
                 std::to_string(std::sqrt(spread)).substr(0, 5) + "); the unit was not turned enough");
      // S = M^½ normalised to determinant 1, so |S (x − c)| is the same for all x.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> me(M);
      Eigen::Matrix3d S = me.eigenvectors() * me.eigenvalues().cwiseSqrt().asDiagonal() * me.eigenvectors().transpose();
      S /= std::cbrt(S.determinant());
      soft[s] = S;
      hard[s] = mean + scale * centre_n;
    }
    const std::vector<double> lambda = array_scales(frames, soft, hard);
    for (size_t s = 0; s < uf.size(); ++s) {
      if (!(lambda[s] > kMinArrayScale && lambda[s] < kMaxArrayScale))
        fail(source, 0, "unit " + unit,
             "sensor " + std::to_string(s) + ": its scale against the unit's other sensors is " +
                 std::to_string(lambda[s]).substr(0, 6) +
                 ": they did not read one turning field (the unit was not turned, or a magnet moved near it)");
      soft[s] /= lambda[s];
    }
    for (size_t s = 0; s < uf.size(); ++s) {
      double radius = 0;
      for (const auto& p : uf[s]) radius += (soft[s] * (p - hard[s])).norm();
      radius /= uf[s].size();
      for (const auto& p : uf[s]) {
        const double e = (soft[s] * (p - hard[s])).norm() / radius - 1.0;
        sum2 += e * e;
        ++n;
      }
    }
    UnitCalibration& u = cal.units[unit];
    u.soft_iron = soft;
    u.hard_iron_uT = hard;
    u.iron_fit_rms_pct = 100.0 * std::sqrt(sum2 / n);
  }
}

void fit_iron(const Rig& rig, const std::string& recording, Calibration& cal) {
  IronFit fit(rig, cal);
  for_each_frame(recording, &rig, [&](const UnitFrame& f) { fit.add(f); });
  fit.finish(cal, recording);
}

}  // namespace magdot::calibration
