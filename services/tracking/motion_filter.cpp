#include "tracking/motion_filter.h"

#include <Eigen/LU>
#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/error.h"
#include "common/geometry.h"

namespace magdot::tracking {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A circular track (φ) turning more than this between frames (deg) may have
// locked onto an alias of its angle (modulo 360°): it starts afresh.
constexpr double kMaxCircularStep_deg = 90.0;

// A frame's measurement variance of one angle: its σ², raised by the
// frame's χ²/dof where that says the noise model underestimates it.
double measurement_variance(double chi2_per_dof, double sigma_deg) {
  if (!std::isfinite(sigma_deg) || sigma_deg <= 0) return kInf;
  const double scale = std::isfinite(chi2_per_dof) ? std::max(1.0, chi2_per_dof) : 1.0;
  return sigma_deg * sigma_deg * scale;
}

bool restarted(uint32_t quality) { return (quality & kQualityRestarted) != 0; }

// One measurement into a joint's tracks (φ for 2-DoF joints only); the sum
// of their log-likelihoods.
double update_tracks(AngleTrack& theta, AngleTrack& phi, int dof, const AngleMeasurement& m) {
  double ll = theta.update(m.t_s, m.angles.theta_deg, measurement_variance(m.chi2_per_dof, m.sigma_theta_deg),
                           restarted(m.quality));
  if (dof == 2)
    ll += phi.update(m.t_s, m.angles.phi_deg, measurement_variance(m.chi2_per_dof, m.sigma_phi_deg),
                     restarted(m.quality));
  return ll;
}

// The frames either track left out, of those its history holds.
uint32_t gated_frames(const AngleTrack& theta, const AngleTrack& phi) {
  return theta.gated_history() | phi.gated_history();
}
constexpr uint32_t kMutable = (1u << kJumpWindow) - 1;

}  // namespace

SmoothingOptions parse_smoothing(const std::string& option, const std::string& value) {
  SmoothingOptions o;
  if (value == "none") return o;
  if (value == "causal") {
    o.mode = Smoothing::kCausal;
  } else if (value == "full") {
    o.mode = Smoothing::kFull;
  } else if (value.rfind("lag:", 0) == 0) {
    o.mode = Smoothing::kLag;
    char* end = nullptr;
    const std::string s = value.substr(4);
    o.lag_s = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(o.lag_s) || o.lag_s <= 0)
      fail("", 0, option, "'" + value + "': the lag must be a number of seconds > 0, as in lag:0.5");
  } else {
    fail("", 0, option, "'" + value + "' is not none, causal, lag:SECONDS or full");
  }
  return o;
}

std::string smoothing_name(const SmoothingOptions& o) {
  switch (o.mode) {
    case Smoothing::kNone: return "none";
    case Smoothing::kCausal: return "causal";
    case Smoothing::kFull: return "full";
    case Smoothing::kLag: break;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "lag:%g", o.lag_s);
  return buf;
}

double AngleTrack::out(double x) const { return circular_ ? wrap_deg(x) : x; }

double AngleTrack::update(double t_s, double z, double r, bool restart) {
  bool gated = false;
  const double ll = step(t_s, z, r, restart, &gated);
  return ll + follow_jump();
}

double AngleTrack::step(double t_s, double z, double r, bool restart, bool* gated) {
  *gated = false;
  Step s;
  const double dt = t_s - t_last_;
  bool start = !any_ || !std::isfinite(last_.p(0, 0)) || restart || dt <= 0 || dt > kMaxGap_s;
  double ll = 0.0;
  if (!start) {
    s.start = false;
    s.dt = dt;
    Eigen::Matrix2d f;
    f << 1.0, dt, 0.0, 1.0;
    Eigen::Matrix2d q;
    q << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
    s.x_pred = f * last_.x;
    s.p_pred = f * last_.p * f.transpose() + q_ * q;
    s.x = s.x_pred;
    s.p = s.p_pred;
    if (std::isfinite(r)) {
      const double y = circular_ ? wrap_deg(z - s.x_pred(0)) : z - s.x_pred(0);
      const double var = s.p_pred(0, 0) + r;
      *gated = y * y > kGate * kGate * var;
      // The likelihood's penalty stops growing at the gate: an outlier costs
      // what one at the gate would (otherwise a tiny q would gate all).
      ll = -0.5 * (std::log(2.0 * M_PI * var) + std::min(y * y / var, kGate * kGate));
      if (!*gated) {
        const Eigen::Vector2d k = s.p_pred.col(0) / var;
        s.x = s.x_pred + k * y;
        s.p = s.p_pred - k * k.transpose() * var;
        if (circular_ && std::abs(s.x(1)) * dt > kMaxCircularStep_deg) start = true;
      }
    }
  }
  if (start) {
    *gated = false;
    ll = 0.0;
    recent_count_ = 0;
    s = Step{};
    s.x << z, 0.0;
    s.p << r, 0.0, 0.0, kStartRate_deg_s * kStartRate_deg_s;
    if (!std::isfinite(r)) s.p.setConstant(std::numeric_limits<double>::quiet_NaN());
    s.x_pred = s.x;
    s.p_pred = s.p;
  } else {
    if (recent_count_ == kJumpWindow) {
      std::move(recent_.begin() + 1, recent_.end(), recent_.begin());
      --recent_count_;
    }
    recent_[static_cast<size_t>(recent_count_++)] = {t_s, z, r, ll, q_, *gated};
  }
  gated_history_ = (gated_history_ << 1) | (*gated ? 1u : 0u);
  any_ = true;
  t_last_ = t_s;
  last_ = s;
  if (hold_) steps_.push_back(s);
  return ll;
}

double AngleTrack::follow_jump() {
  int gated = 0, first = -1;
  for (int i = 0; i < recent_count_; ++i)
    if (recent_[static_cast<size_t>(i)].gated && gated++ == 0) first = i;
  if (gated < kJumpGated) return 0.0;
  // Rows the lag smoother has already written keep their steps.
  const int n = recent_count_;
  const int from = hold_ ? std::max(first, n - static_cast<int>(steps_.size())) : first;
  const int count = n - from;
  if (count <= 0) return 0.0;
  std::array<Taken, kJumpWindow> again{};
  std::copy(recent_.begin() + from, recent_.begin() + n, again.begin());
  // A jump costs what its kJumpGated frames cost as outliers: without that
  // price a tiny q would find a jump everywhere and be the likeliest.
  double ll = again[0].gated ? kJumpGated * again[0].ll : 0.0;
  for (int i = 0; i < count; ++i) ll -= again[static_cast<size_t>(i)].ll;
  if (hold_) steps_.erase(steps_.end() - count, steps_.end());
  gated_history_ >>= count;
  const double q = q_;
  for (int i = 0; i < count; ++i) {
    const Taken& m = again[static_cast<size_t>(i)];
    q_ = m.q;
    bool g = false;
    ll += step(m.t_s, m.z, m.r, i == 0, &g);
  }
  q_ = q;
  return ll + follow_jump();  // the frames taken again may show a later jump
}

std::pair<double, double> AngleTrack::filtered() const { return {out(last_.x(0)), last_.p(0, 0)}; }

std::vector<std::pair<double, double>> AngleTrack::smoothed(size_t count) const {
  std::vector<std::pair<double, double>> r(std::min(count, steps_.size()));
  if (r.empty()) return r;
  size_t k = steps_.size() - 1;
  Eigen::Vector2d xs = steps_[k].x;
  Eigen::Matrix2d ps = steps_[k].p;
  for (;; --k) {
    if (k < r.size()) r[k] = {out(xs(0)), ps(0, 0)};
    if (k == 0) break;
    const Step& next = steps_[k];
    const Step& here = steps_[k - 1];
    if (next.start || !next.p_pred.allFinite()) {  // a segment ends at k - 1
      xs = here.x;
      ps = here.p;
      continue;
    }
    Eigen::Matrix2d f;
    f << 1.0, next.dt, 0.0, 1.0;
    const Eigen::Matrix2d c = here.p * f.transpose() * next.p_pred.inverse();
    xs = here.x + c * (xs - next.x_pred);
    ps = here.p + c * (ps - next.p_pred) * c.transpose();
  }
  return r;
}

double SmoothingOptions::motion_noise_at(double t_s) const {
  if (motion_noise_schedule.empty() || !(motion_noise_window_s > 0)) return motion_noise;
  const double k = std::floor(t_s / motion_noise_window_s);
  const size_t last = motion_noise_schedule.size() - 1;
  return motion_noise_schedule[k <= 0 ? 0 : std::min(last, static_cast<size_t>(k))];
}

void check_motion_noise_schedule(const SmoothingOptions& o) {
  if (o.motion_noise_schedule.empty()) return;
  if (!(o.motion_noise_window_s > 0))
    fail("", 0, "--motion-noise-window", "a motion noise per window needs the windows' length in seconds");
  for (double q : o.motion_noise_schedule)
    if (!(q > 0) || !std::isfinite(q)) fail("", 0, "--motion-noise", "every window's motion noise must be > 0");
}

JointSmoother::JointSmoother(int dof, const SmoothingOptions& options, Emit emit)
    : dof_(dof), o_(options), emit_(std::move(emit)), theta_(options.motion_noise, false, o_.mode != Smoothing::kCausal),
      phi_(options.motion_noise, true, o_.mode != Smoothing::kCausal) {
  check_motion_noise_schedule(o_);
  if (!o_.motion_noise_schedule.empty()) return;
  if (!(o_.motion_noise > 0) || !std::isfinite(o_.motion_noise))
    fail("", 0, "--motion-noise", "a live filter needs a motion noise > 0 (deg^2/s^3)");
}

AngleMeasurement measurement_of(double t_s, const JointEstimate& e) {
  return {t_s, e.angles, e.sigma.sigma_theta_deg, e.sigma.sigma_phi_deg, e.chi2_per_dof, e.quality};
}

JointEstimate estimate_of(const AngleMeasurement& m) {
  JointEstimate e;
  e.angles = m.angles;
  e.sigma.sigma_theta_deg = m.sigma_theta_deg;
  e.sigma.sigma_phi_deg = m.sigma_phi_deg;
  e.chi2_per_dof = m.chi2_per_dof;
  e.quality = m.quality;
  return e;
}

JointEstimate JointSmoother::with_posterior(JointEstimate e, std::pair<double, double> theta,
                                            std::pair<double, double> phi) const {
  e.angles.theta_deg = theta.first;
  e.sigma.sigma_theta_deg = std::sqrt(theta.second);
  if (dof_ == 2) {
    e.angles.phi_deg = phi.first;
    e.sigma.sigma_phi_deg = std::sqrt(phi.second);
  }
  return e;
}

void JointSmoother::push(double t_s, const JointEstimate& e) {
  if (!o_.motion_noise_schedule.empty()) {
    theta_.set_motion_noise(o_.motion_noise_at(t_s));
    phi_.set_motion_noise(o_.motion_noise_at(t_s));
  }
  update_tracks(theta_, phi_, dof_, measurement_of(t_s, e));
  // The frame kJumpWindow back is now beyond a jump's reach.
  downweighted_final_ += (gated_frames(theta_, phi_) >> kJumpWindow) & 1u;
  // Causal: out at once, nothing held (so nothing allocated a frame).
  if (o_.mode == Smoothing::kCausal) return emit_(t_s, with_posterior(e, theta_.filtered(), phi_.filtered()));
  waiting_.emplace_back(t_s, e);
  if (o_.mode == Smoothing::kLag) {
    size_t due = 0;
    while (due < waiting_.size() && waiting_[due].first <= t_s - o_.lag_s) ++due;
    if (due) emit_front(due);
  }
}

long JointSmoother::downweighted() const {
  return downweighted_final_ + static_cast<long>(std::bitset<32>(gated_frames(theta_, phi_) & kMutable).count());
}

void JointSmoother::finish() {
  if (!waiting_.empty()) emit_front(waiting_.size());
}

void JointSmoother::emit_front(size_t count) {
  const auto th = theta_.smoothed(count);
  const auto ph = dof_ == 2 ? phi_.smoothed(count) : std::vector<std::pair<double, double>>(count);
  for (size_t i = 0; i < count; ++i) emit_(waiting_[i].first, with_posterior(waiting_[i].second, th[i], ph[i]));
  waiting_.erase(waiting_.begin(), waiting_.begin() + static_cast<long>(count));
  theta_.drop_front(count);
  if (dof_ == 2) phi_.drop_front(count);
}

double estimate_motion_noise(const std::vector<AngleMeasurement>& rows, int dof) {
  if (rows.size() < 3) return kHumanMotionNoise;
  constexpr double kFrom = -1.0, kTo = 8.0, kStep = 0.125;
  auto log_likelihood = [&](double log_q) {
    AngleTrack theta(std::pow(10.0, log_q), false, false), phi(std::pow(10.0, log_q), true, false);
    double ll = 0.0;
    for (const auto& m : rows) ll += update_tracks(theta, phi, dof, m);
    return ll;
  };
  std::vector<double> ll;
  for (double g = kFrom; g <= kTo + 1e-9; g += kStep) ll.push_back(log_likelihood(g));
  const size_t best = static_cast<size_t>(std::max_element(ll.begin(), ll.end()) - ll.begin());
  double g = kFrom + kStep * static_cast<double>(best);
  if (best > 0 && best + 1 < ll.size()) {
    const double a = ll[best - 1], b = ll[best], c = ll[best + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature < 0) g += kStep * 0.5 * (a - c) / curvature;
  }
  return std::pow(10.0, g);
}

std::vector<double> estimate_motion_noise_schedule(const std::vector<AngleMeasurement>& rows, int dof,
                                                   double window_s) {
  std::vector<double> out;
  if (rows.empty() || !(window_s > 0)) return out;
  const double whole = estimate_motion_noise(rows, dof);
  std::vector<std::vector<AngleMeasurement>> windows;
  for (const auto& m : rows) {
    const size_t k = m.t_s > 0 ? static_cast<size_t>(std::floor(m.t_s / window_s)) : 0;
    if (windows.size() <= k) windows.resize(k + 1);
    windows[k].push_back(m);
  }
  for (const auto& w : windows) out.push_back(w.size() >= kMinWindowRows ? estimate_motion_noise(w, dof) : whole);
  return out;
}

}  // namespace magdot::tracking
