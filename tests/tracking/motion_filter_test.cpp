// The motion filter against tracks drawn from its own prior (where the
// posterior's σ must be honest), against the batch solution of the same
// linear-Gaussian model, and on outliers, wraps, restarts and gaps.
#include "tracking/motion_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "common/error.h"
#include "common/geometry.h"

namespace magdot::tracking {
namespace {

struct Track {
  std::vector<double> t, truth, z;
};

// A constant-velocity track whose acceleration is white noise of density q,
// sampled exactly at `rate_hz`, measured with noise σ.
Track draw_track(double q, double rate_hz, double seconds, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  const double dt = 1.0 / rate_hz;
  Eigen::Matrix2d qd;
  qd << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  const Eigen::Matrix2d l = (q * qd).llt().matrixL();
  Eigen::Vector2d x(40.0, 0.0);
  Track tr;
  for (int k = 0; k < static_cast<int>(seconds * rate_hz); ++k) {
    if (k) {
      x = Eigen::Vector2d(x(0) + dt * x(1), x(1)) + l * Eigen::Vector2d(n01(rng), n01(rng));
    }
    tr.t.push_back(k * dt);
    tr.truth.push_back(x(0));
    tr.z.push_back(x(0) + sigma * n01(rng));
  }
  return tr;
}

JointEstimate measured(double z, double sigma) {
  JointEstimate e;
  e.angles.theta_deg = z;
  e.sigma.sigma_theta_deg = sigma;
  e.chi2_per_dof = 1.0;
  return e;
}

struct Out {
  std::vector<double> t, value, sigma;
};

Out run(const Track& tr, double sigma, SmoothingOptions o) {
  Out out;
  JointSmoother f(1, o, [&](double t, const JointEstimate& e) {
    out.t.push_back(t);
    out.value.push_back(e.angles.theta_deg);
    out.sigma.push_back(e.sigma.sigma_theta_deg);
  });
  for (size_t k = 0; k < tr.t.size(); ++k) f.push(tr.t[k], measured(tr.z[k], sigma));
  f.finish();
  return out;
}

SmoothingOptions mode(Smoothing m, double q, double lag = 0.0) {
  SmoothingOptions o;
  o.mode = m;
  o.motion_noise = q;
  o.lag_s = lag;
  return o;
}

struct Score {
  double rmse, within_2sigma, rms_sigma;
};

Score score(const Track& tr, const Out& out, size_t skip) {
  EXPECT_EQ(out.t.size(), tr.t.size());
  double s2 = 0, sig2 = 0;
  long within = 0, n = 0;
  for (size_t k = skip; k < out.t.size(); ++k) {
    EXPECT_DOUBLE_EQ(out.t[k], tr.t[k]) << "rows keep their order";
    const double e = out.value[k] - tr.truth[k];
    s2 += e * e;
    sig2 += out.sigma[k] * out.sigma[k];
    within += std::abs(e) <= 2.0 * out.sigma[k];
    ++n;
  }
  return {std::sqrt(s2 / n), double(within) / n, std::sqrt(sig2 / n)};
}

constexpr double kQ = 4.0e4, kRate = 100.0, kSigma = 2.5;

TEST(MotionFilter, ItsPosteriorSigmaIsHonestOnItsOwnPrior) {
  const Track tr = draw_track(kQ, kRate, 120.0, kSigma, 7);
  for (const auto& [name, o] : {std::pair{"causal", mode(Smoothing::kCausal, kQ)},
                                std::pair{"lag:0.2", mode(Smoothing::kLag, kQ, 0.2)},
                                std::pair{"full", mode(Smoothing::kFull, kQ)}}) {
    const Score s = score(tr, run(tr, kSigma, o), 100);
    std::printf("%-8s rmse %.3f deg (raw %.3f), rms sigma %.3f, within 2 sigma %.1f%%\n", name, s.rmse, kSigma,
                s.rms_sigma, 100 * s.within_2sigma);
    EXPECT_GT(s.within_2sigma, 0.93) << name;
    EXPECT_LT(s.within_2sigma, 0.97) << name;
    EXPECT_NEAR(s.rmse / s.rms_sigma, 1.0, 0.1) << name;
    EXPECT_LT(s.rmse, kSigma) << name;
  }
  const double causal = score(tr, run(tr, kSigma, mode(Smoothing::kCausal, kQ)), 100).rmse;
  const double lag = score(tr, run(tr, kSigma, mode(Smoothing::kLag, kQ, 0.2)), 100).rmse;
  const double full = score(tr, run(tr, kSigma, mode(Smoothing::kFull, kQ)), 100).rmse;
  EXPECT_LT(lag, causal);
  EXPECT_LE(full, lag * 1.001);
}

// The smoother's mean and variance are the batch solution of the same
// model: the states' Gaussian posterior from all measurements at once.
TEST(MotionFilter, TheSmootherIsTheBatchSolution) {
  const Track tr = draw_track(kQ, kRate, 0.3, kSigma, 3);
  const Out out = run(tr, kSigma, mode(Smoothing::kFull, kQ));
  const int n = static_cast<int>(tr.t.size());
  // Information matrix and vector over the 2n states (angle, rate).
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  h(1, 1) += 1.0 / (kStartRate_deg_s * kStartRate_deg_s);  // the rate's prior at a start
  for (int k = 0; k < n; ++k) {
    h(2 * k, 2 * k) += 1.0 / (kSigma * kSigma);
    b(2 * k) += tr.z[k] / (kSigma * kSigma);
    if (k == 0) continue;
    const double dt = tr.t[k] - tr.t[k - 1];
    Eigen::Matrix2d q;
    q << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
    const Eigen::Matrix2d w = (kQ * q).inverse();
    Eigen::Matrix<double, 2, 4> a;  // x_k - F x_{k-1}
    a << -1.0, -dt, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0;
    h.block<4, 4>(2 * k - 2, 2 * k - 2) += a.transpose() * w * a;
  }
  const Eigen::VectorXd x = h.ldlt().solve(b);
  const Eigen::MatrixXd cov = h.inverse();
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR(out.value[k], x(2 * k), 1e-9) << k;
    EXPECT_NEAR(out.sigma[k], std::sqrt(cov(2 * k, 2 * k)), 1e-9) << k;
  }
}

TEST(MotionFilter, ALagLongerThanTheRecordingIsTheFullSmoother) {
  const Track tr = draw_track(kQ, kRate, 5.0, kSigma, 5);
  const Out full = run(tr, kSigma, mode(Smoothing::kFull, kQ));
  const Out lag = run(tr, kSigma, mode(Smoothing::kLag, kQ, 100.0));
  ASSERT_EQ(full.value.size(), lag.value.size());
  for (size_t k = 0; k < full.value.size(); ++k) {
    EXPECT_NEAR(full.value[k], lag.value[k], 1e-12);
    EXPECT_NEAR(full.sigma[k], lag.sigma[k], 1e-12);
  }
}

// A lag of L gives each row from the frames up to L later: it is emitted
// only once a frame L later has come.
TEST(MotionFilter, ALaggedRowWaitsForTheFramesAfterIt) {
  std::vector<double> emitted_at;
  double now = 0;
  bool finishing = false;  // finish() emits the rest at once
  JointSmoother f(1, mode(Smoothing::kLag, kQ, 0.1), [&](double t, const JointEstimate&) {
    if (!finishing) {
      EXPECT_LE(t, now - 0.1 + 1e-12);
    }
    emitted_at.push_back(now);
  });
  for (int k = 0; k < 100; ++k) {
    now = k * 0.01;
    f.push(now, measured(10.0, kSigma));
  }
  EXPECT_EQ(emitted_at.size(), 90u);
  finishing = true;
  f.finish();
  EXPECT_EQ(emitted_at.size(), 100u);
}

TEST(MotionFilter, AnOutlierIsDownWeightedNotAveragedIn) {
  Track tr = draw_track(kQ, kRate, 10.0, kSigma, 11);
  const size_t spike = 500;
  tr.z[spike] = tr.truth[spike] + 40.0;
  for (Smoothing m : {Smoothing::kCausal, Smoothing::kFull}) {
    Out out;
    JointSmoother f(1, mode(m, kQ), [&](double, const JointEstimate& e) { out.value.push_back(e.angles.theta_deg); });
    for (size_t k = 0; k < tr.t.size(); ++k) f.push(tr.t[k], measured(tr.z[k], kSigma));
    f.finish();
    EXPECT_GE(f.downweighted(), 1);
    EXPECT_LT(f.downweighted(), 10);
    // Averaged in with its σ, the spike would pull the estimate by over 10°.
    EXPECT_LT(std::abs(out.value[spike] - tr.truth[spike]), 2.0 * kSigma);
  }
}

// The angle jumps by 80° (across the wrap for φ) at frame 100. `hidden`: one
// frame after it still reads the old angle, within the gate of the
// prediction, as a turn-around's frame can while the prediction's σ grows.
std::vector<double> across_a_jump(Smoothing m, bool circular, bool hidden, long* downweighted) {
  std::vector<double> out;
  JointSmoother f(circular ? 2 : 1, mode(m, kQ, 0.5), [&](double, const JointEstimate& e) {
    out.push_back(circular ? e.angles.phi_deg : e.angles.theta_deg);
  });
  for (int k = 0; k < 200; ++k) {
    const double a = k < 100 || (hidden && k == 102) ? 170.0 : -110.0;
    JointEstimate e = measured(circular ? 45.0 : a, kSigma);
    e.angles.phi_deg = a;
    e.sigma.sigma_phi_deg = kSigma;
    f.push(k * 0.01, e);
  }
  f.finish();
  *downweighted = f.downweighted();
  return out;
}

double off_by(double value, bool circular) { return circular ? wrap_deg(value + 110.0) : value + 110.0; }

// The causal filter follows once kJumpGated frames are beyond the gate; the
// frames it predicted through are then not counted as left out.
TEST(MotionFilter, AJumpIsFollowedAfterAFewFramesBeyondTheGate) {
  for (bool circular : {false, true})
    for (bool hidden : {false, true}) {
      long downweighted = -1;
      const auto out = across_a_jump(Smoothing::kCausal, circular, hidden, &downweighted);
      EXPECT_EQ(downweighted, hidden ? 1 : 0) << circular;
      for (int k = 100 + kJumpGated - 1 + (hidden ? 1 : 0); k < 200; ++k)
        EXPECT_NEAR(off_by(out[k], circular), 0.0, 1e-6) << circular << " " << k;
    }
}

// The smoothers start the track again at the jump's first frame, so no row
// after it is left to a prediction from before it.
TEST(MotionFilter, TheSmoothersFollowAJumpFromItsFirstFrame) {
  for (Smoothing m : {Smoothing::kFull, Smoothing::kLag})
    for (bool circular : {false, true})
      for (bool hidden : {false, true}) {
        long downweighted = -1;
        const auto out = across_a_jump(m, circular, hidden, &downweighted);
        ASSERT_EQ(out.size(), 200u);
        EXPECT_EQ(downweighted, hidden ? 1 : 0);
        for (int k = 0; k < 100; ++k) EXPECT_NEAR(circular ? wrap_deg(out[k] - 170.0) : out[k] - 170.0, 0.0, 1e-6) << k;
        for (int k = 100; k < 200; ++k)
          EXPECT_NEAR(off_by(out[k], circular), 0.0, 1e-6) << static_cast<int>(m) << circular << hidden << " " << k;
      }
}

TEST(MotionFilter, AFlaggedFramesLargeChiSquareWidensItsMeasurement) {
  // One frame at 20° off with χ²/dof 100: its variance is 100 σ², so it
  // moves the estimate by about a hundredth of what an honest one would.
  double last = 0;
  JointSmoother g(1, mode(Smoothing::kCausal, kQ), [&](double, const JointEstimate& e) { last = e.angles.theta_deg; });
  for (int k = 0; k < 200; ++k) g.push(k * 0.01, measured(0.0, kSigma));
  JointEstimate bad = measured(5.0, kSigma);
  bad.chi2_per_dof = 100.0;
  bad.quality = kQualityResidual;
  g.push(2.0, bad);
  EXPECT_GT(last, 0.0);
  EXPECT_LT(last, 0.1);
  EXPECT_EQ(g.downweighted(), 0);
}

TEST(MotionFilter, PhiIsFilteredAcrossTheWrap) {
  // φ turning steadily through ±180°.
  std::mt19937 rng(2);
  std::normal_distribution<double> n01;
  JointSmoother f(2, mode(Smoothing::kFull, kQ), [&](double t, const JointEstimate& e) {
    const double truth = wrap_deg(150.0 + 30.0 * t);
    EXPECT_LT(std::abs(wrap_deg(e.angles.phi_deg - truth)), 4.0 * e.sigma.sigma_phi_deg) << t;
    EXPECT_GT(e.angles.phi_deg, -180.0);
    EXPECT_LE(e.angles.phi_deg, 180.0);
  });
  for (int k = 0; k < 300; ++k) {
    const double t = k * 0.01;
    JointEstimate e = measured(60.0 + kSigma * n01(rng), kSigma);
    e.angles.phi_deg = wrap_deg(150.0 + 30.0 * t + kSigma * n01(rng));
    e.sigma.sigma_phi_deg = kSigma;
    f.push(t, e);
  }
  f.finish();
}

TEST(MotionFilter, ARestartOrAGapStartsTheTrackAfresh) {
  double last = 0, last_sigma = 0;
  JointSmoother f(1, mode(Smoothing::kCausal, kQ), [&](double, const JointEstimate& e) {
    last = e.angles.theta_deg;
    last_sigma = e.sigma.sigma_theta_deg;
  });
  for (int k = 0; k < 100; ++k) f.push(k * 0.01, measured(10.0, kSigma));
  EXPECT_LT(last_sigma, kSigma);
  JointEstimate jump = measured(80.0, kSigma);
  jump.quality = kQualityRestarted;
  f.push(1.0, jump);
  EXPECT_DOUBLE_EQ(last, 80.0);
  EXPECT_DOUBLE_EQ(last_sigma, kSigma);
  f.push(1.01, measured(80.0, kSigma));
  f.push(1.01 + kMaxGap_s + 0.5, measured(20.0, kSigma));
  EXPECT_DOUBLE_EQ(last, 20.0);
  EXPECT_DOUBLE_EQ(last_sigma, kSigma);
}

TEST(MotionFilter, AFrameWithoutASigmaIsAPredictionOnly) {
  double last = 0, last_sigma = 0;
  JointSmoother f(1, mode(Smoothing::kCausal, kQ), [&](double, const JointEstimate& e) {
    last = e.angles.theta_deg;
    last_sigma = e.sigma.sigma_theta_deg;
  });
  for (int k = 0; k < 100; ++k) f.push(k * 0.01, measured(10.0, kSigma));
  const double before = last_sigma;
  f.push(1.0, measured(70.0, std::nan("")));
  EXPECT_NEAR(last, 10.0, 0.5);
  EXPECT_GT(last_sigma, before);
}

TEST(MotionFilter, TheMaximumLikelihoodMotionNoiseIsTheTrackOne) {
  for (double q : {1.0e2, 4.0e4, 1.0e6}) {
    const Track tr = draw_track(q, kRate, 60.0, kSigma, 13);
    std::vector<AngleMeasurement> ms;
    for (size_t k = 0; k < tr.t.size(); ++k) ms.push_back({tr.t[k], {tr.z[k], 0.0}, kSigma, 0.0, 1.0, kQualityOk});
    const double est = estimate_motion_noise(ms, 1);
    std::printf("q %.3g: estimated %.3g\n", q, est);
    // The likelihood's penalty is capped at the gate, which leans it a little.
    EXPECT_GT(est, q / 1.6);
    EXPECT_LT(est, q * 1.6);
  }
}

// A quiet half minute (q 1e3) then a brisk one (1e6): the maximum-likelihood
// q of each 30 s window is that window's, and the smoother with them beats
// the one with a single q for both, its σ still honest.
TEST(MotionFilter, AMotionNoisePerWindowFollowsTheMotion) {
  const Track quiet = draw_track(1.0e3, kRate, 30.0, kSigma, 21), brisk = draw_track(1.0e6, kRate, 30.0, kSigma, 22);
  Track tr = quiet;
  const double shift = quiet.truth.back() - brisk.truth.front();
  for (size_t k = 0; k < brisk.t.size(); ++k) {
    tr.t.push_back(30.0 + brisk.t[k]);
    tr.truth.push_back(brisk.truth[k] + shift);
    tr.z.push_back(brisk.z[k] + shift);
  }
  std::vector<AngleMeasurement> ms;
  for (size_t k = 0; k < tr.t.size(); ++k) ms.push_back({tr.t[k], {tr.z[k], 0.0}, kSigma, 0.0, 1.0, kQualityOk});
  const std::vector<double> qs = estimate_motion_noise_schedule(ms, 1, 30.0);
  ASSERT_EQ(qs.size(), 2u);
  std::printf("per window: %.3g, %.3g; whole: %.3g\n", qs[0], qs[1], estimate_motion_noise(ms, 1));
  EXPECT_GT(qs[0], 1.0e3 / 1.6);
  EXPECT_LT(qs[0], 1.0e3 * 1.6);
  EXPECT_GT(qs[1], 1.0e6 / 1.6);
  EXPECT_LT(qs[1], 1.0e6 * 1.6);
  SmoothingOptions windows = mode(Smoothing::kFull, 1.0);
  windows.motion_noise_window_s = 30.0;
  windows.motion_noise_schedule = qs;
  const Score per_window = score(tr, run(tr, kSigma, windows), 100);
  const Score one = score(tr, run(tr, kSigma, mode(Smoothing::kFull, estimate_motion_noise(ms, 1))), 100);
  std::printf("full smoother: rmse %.3f per window, %.3f with one q; within 2σ %.3f\n", per_window.rmse, one.rmse,
              per_window.within_2sigma);
  EXPECT_LT(per_window.rmse, 0.9 * one.rmse);
  EXPECT_GT(per_window.within_2sigma, 0.93);
  EXPECT_LT(per_window.within_2sigma, 0.97);
  // A schedule needs its windows' length.
  windows.motion_noise_window_s = 0.0;
  EXPECT_THROW(JointSmoother(1, windows, [](double, const JointEstimate&) {}), Error);
}

TEST(MotionFilter, ItsOptionIsParsedOrRefusedByName) {
  EXPECT_EQ(parse_smoothing("--smooth", "none").mode, Smoothing::kNone);
  EXPECT_EQ(parse_smoothing("--smooth", "causal").mode, Smoothing::kCausal);
  EXPECT_EQ(parse_smoothing("--smooth", "full").mode, Smoothing::kFull);
  const auto lag = parse_smoothing("--smooth", "lag:0.25");
  EXPECT_EQ(lag.mode, Smoothing::kLag);
  EXPECT_DOUBLE_EQ(lag.lag_s, 0.25);
  EXPECT_EQ(smoothing_name(lag), "lag:0.25");
  for (const char* bad : {"lag:", "lag:0", "lag:-1", "lag:1s", "smooth", ""}) {
    try {
      parse_smoothing("--smooth", bad);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--smooth"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(JointSmoother(1, mode(Smoothing::kCausal, 0.0), [](double, const JointEstimate&) {}), Error);
}

}  // namespace
}  // namespace magdot::tracking
