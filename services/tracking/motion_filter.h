#pragma once
// Motion filtering of a joint's angles over time. Each angle is a
// constant-velocity track whose acceleration is white noise of power spectral
// density q (deg²/s³): the motion prior. Each frame's angle is a measurement
// whose variance is its per-frame σ², scaled up by the frame's χ²/dof when
// that exceeds 1. A measurement whose innovation lies beyond kGate σ is an
// outlier: it is left out (weight 0, counted as down-weighted), not averaged
// in; the track predicts through it.
//  - causal: the Kalman filter (no latency added);
//  - lag:L: the fixed-lag smoother, each row from the frames up to L s later;
//  - full: the Rauch–Tung–Striebel smoother over the whole recording.
// kJumpGated such innovations among kJumpWindow frames in a row say the
// angle jumped: the track starts afresh at the first of them and takes the
// frames since again. The σ written is the posterior's. Fed the per-frame Cramér-Rao bound as σ,
// the same recursions give the Bayesian Cramér-Rao bound of the prior: the
// model is linear and Gaussian, so the posterior covariance is that bound.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tracking/joint_tracker.h"

namespace magdot::tracking {

enum class Smoothing { kNone, kCausal, kLag, kFull };

// q for human limb motion (deg²/s³): white acceleration of this density has
// an RMS of about 2000 deg/s² over the 0–10 Hz band of gait (a running knee).
constexpr double kHumanMotionNoise = 4.0e5;
// Innovations beyond this many σ are down-weighted.
constexpr double kGate = 3.0;
// The rate's prior at a start (deg/s): a limb's brisk turn. Wider, two
// frames across a jump give a rate the next frames then alias onto (φ
// modulo 360°).
constexpr double kStartRate_deg_s = 300.0;
// A gap in a track longer than this (s) starts it afresh.
constexpr double kMaxGap_s = 1.0;
// So do this many innovations beyond the gate among this many frames in a
// row: the angle jumped (a restart, a motion the prior does not allow), and
// the track follows it rather than down-weighting it for ever. It starts
// again at the first of them, so the frames since then are not left out
// (a track that ended on predictions would hold them to the smoother);
// one frame within the gate among them (the prediction's σ grows while it
// gates) does not hide the jump.
constexpr int kJumpGated = 3;
constexpr int kJumpWindow = 5;

struct SmoothingOptions {
  Smoothing mode = Smoothing::kNone;
  double lag_s = 0.0;  // kLag
  // q (deg²/s³); 0 asks for its maximum-likelihood estimate from the whole
  // recording, per joint (offline only).
  double motion_noise = kHumanMotionNoise;
  // Offline only: q in windows of this many seconds of frame time (window k
  // from k·W to (k + 1)·W), one value each (the last holds beyond it); with
  // motion_noise 0 each window's maximum-likelihood q. 0: one q throughout.
  double motion_noise_window_s = 0.0;
  std::vector<double> motion_noise_schedule;
  // q at frame time t_s.
  double motion_noise_at(double t_s) const;
};

// Throws Error naming the option where `o` has a motion noise per window
// but no windows' length, or a window's is not > 0.
void check_motion_noise_schedule(const SmoothingOptions& o);

// "none", "causal", "lag:SECONDS" or "full"; throws Error naming `option`.
SmoothingOptions parse_smoothing(const std::string& option, const std::string& value);
std::string smoothing_name(const SmoothingOptions& o);

// One angle's constant-velocity track (state: angle in deg, rate in deg/s).
// `circular` angles (φ) take innovations modulo 360°.
class AngleTrack {
 public:
  struct Step {
    double dt = 0;       // since the previous step; a fresh start has none
    bool start = true;   // the track (re)started here
    Eigen::Vector2d x_pred = Eigen::Vector2d::Zero(), x = Eigen::Vector2d::Zero();
    Eigen::Matrix2d p_pred = Eigen::Matrix2d::Zero(), p = Eigen::Matrix2d::Zero();
  };
  // `hold`: keep the steps for smoothing (a causal filter needs only the last).
  AngleTrack(double q, bool circular, bool hold = true) : q_(q), circular_(circular), hold_(hold) {}
  // q from the next step on.
  void set_motion_noise(double q) { q_ = q; }
  // A measurement z of variance r at t_s (r not finite: none, a prediction
  // only). Returns its log-likelihood under the track (0 for a start or a
  // prediction), plus, where it found a jump and took the frames since
  // again, the change in theirs.
  double update(double t_s, double z, double r, bool restart);
  // Bit k: the measurement k frames back was left out by the gate. Bits
  // below kJumpWindow can still change (a jump found takes those frames
  // again); the others are final.
  uint32_t gated_history() const { return gated_history_; }
  // The smoothed (angle, variance) of the first `count` steps held, from all
  // steps held (Rauch–Tung–Striebel, each segment on its own).
  std::vector<std::pair<double, double>> smoothed(size_t count) const;
  // The filtered (angle, variance) of the newest step.
  std::pair<double, double> filtered() const;
  void drop_front(size_t n) { steps_.erase(steps_.begin(), steps_.begin() + static_cast<long>(n)); }
  size_t held() const { return steps_.size(); }

 private:
  // A measurement as the track took it: what a jump found takes again.
  struct Taken {
    double t_s = 0, z = 0, r = 0, ll = 0, q = 0;
    bool gated = false;
  };
  double out(double x) const;
  // One step from the newest; `gated` tells whether the gate left z out.
  double step(double t_s, double z, double r, bool restart, bool* gated);
  // Where kJumpGated of the frames since the last start were gated: start
  // again at the first of them, take the rest again; the change in their
  // log-likelihood.
  double follow_jump();
  double q_;
  bool circular_;
  bool hold_;
  double t_last_ = 0;
  bool any_ = false;
  std::array<Taken, kJumpWindow> recent_{};  // since the last start, oldest first
  int recent_count_ = 0;
  uint32_t gated_history_ = 0;
  Step last_;               // the newest step: what the next one follows
  std::deque<Step> steps_;  // the steps held for smoothing
};

// What the filter reads of an estimate.
struct AngleMeasurement {
  double t_s = 0;
  Angles angles;
  double sigma_theta_deg = 0, sigma_phi_deg = 0, chi2_per_dof = 0;
  uint32_t quality = kQualityOk;
};

// A joint's estimates through the filter of `options`: each estimate goes
// to `emit` with its angles and σ replaced by the posterior's, at once
// (causal), L s of frame time later (lag) or at finish (full). Rows keep
// their order; nothing is dropped.
class JointSmoother {
 public:
  using Emit = std::function<void(double t_s, const JointEstimate&)>;
  JointSmoother(int dof, const SmoothingOptions& options, Emit emit);
  void push(double t_s, const JointEstimate& e);
  // Emits what waits, smoothed from the frames so far; the track goes on.
  void finish();
  // Frames the gate left out (those a jump took again are not).
  long downweighted() const;

 private:
  void emit_front(size_t count);
  // `e` with the posterior of its angles: (angle, variance) of θ and φ.
  JointEstimate with_posterior(JointEstimate e, std::pair<double, double> theta,
                               std::pair<double, double> phi) const;
  int dof_;
  SmoothingOptions o_;
  Emit emit_;
  AngleTrack theta_, phi_;
  std::deque<std::pair<double, JointEstimate>> waiting_;
  long downweighted_final_ = 0;  // frames left out beyond the tracks' reach back
};


// An estimate as the filter reads it, and a bare estimate of a measurement
// (what replay holds of each row is the measurement).
AngleMeasurement measurement_of(double t_s, const JointEstimate& e);
JointEstimate estimate_of(const AngleMeasurement& m);

// The maximum-likelihood q (deg²/s³) of a joint's estimates in time order:
// the innovations' likelihood over q from 1e-1 to 1e8, on a grid of eighth
// decades refined by a parabola through the best three.
double estimate_motion_noise(const std::vector<AngleMeasurement>& rows, int dof);
// The maximum-likelihood q of each window of `window_s` seconds, each from
// its own rows (a window of fewer than kMinWindowRows: the whole
// recording's), up to the last row's window.
constexpr size_t kMinWindowRows = 50;
std::vector<double> estimate_motion_noise_schedule(const std::vector<AngleMeasurement>& rows, int dof,
                                                   double window_s);

}  // namespace magdot::tracking
