#include "acquisition/sim/motion.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.h"
#include "common/geometry.h"
#include "common/limits.h"

namespace magdot::sim {
namespace {

// Smooth 0→1 over [0, 1] with zero slope at both ends.
double ease(double u) { return 0.5 - 0.5 * std::cos(kPi * std::clamp(u, 0.0, 1.0)); }

// Sweep between two angles (θ, or θ and φ) and back, `cycles` times.
class Sweep : public MotionSegment {
 public:
  Sweep(Angles a, Angles b, double period, int cycles)
      : a_(a), b_(b), period_(period), cycles_(cycles) {}
  double duration_s() const override { return period_ * cycles_; }
  Angles at(double t, const Angles&) const override {
    const double u = 0.5 - 0.5 * std::cos(2 * kPi * t / period_);
    return {a_.theta_deg + u * (b_.theta_deg - a_.theta_deg),
            a_.phi_deg + u * (b_.phi_deg - a_.phi_deg)};
  }

 private:
  Angles a_, b_;
  double period_;
  int cycles_;
};

// Holds at an angle, reached from the previous state over `ramp_s`.
class Hold : public MotionSegment {
 public:
  Hold(Angles s, double duration, double ramp) : s_(s), duration_(duration), ramp_(ramp) {}
  double duration_s() const override { return duration_; }
  Angles at(double t, const Angles& start) const override {
    const double u = ramp_ > 0 ? ease(t / ramp_) : 1.0;
    return {start.theta_deg + u * (s_.theta_deg - start.theta_deg),
            start.phi_deg + u * (s_.phi_deg - start.phi_deg)};
  }

 private:
  Angles s_;
  double duration_, ramp_;
};

// Smooth random motion within ranges: a sum of sinusoids with random
// frequencies (up to max_hz) and phases, mapped into [lo, hi].
class RandomMotion : public MotionSegment {
 public:
  RandomMotion(double duration, double t_lo, double t_hi, double p_lo, double p_hi, double max_hz,
               unsigned long seed)
      : duration_(duration), t_lo_(t_lo), t_hi_(t_hi), p_lo_(p_lo), p_hi_(p_hi) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> f(0.05, max_hz), ph(0, 2 * kPi);
    for (int axis = 0; axis < 2; ++axis)
      for (int i = 0; i < kTerms; ++i) terms_[axis][i] = {f(rng), ph(rng)};
  }
  double duration_s() const override { return duration_; }
  Angles at(double t, const Angles&) const override {
    return {t_lo_ + (t_hi_ - t_lo_) * unit(0, t), p_lo_ + (p_hi_ - p_lo_) * unit(1, t)};
  }

 private:
  static constexpr int kTerms = 4;
  double unit(int axis, double t) const {
    double s = 0;
    for (const auto& [f, ph] : terms_[axis]) s += std::sin(2 * kPi * f * t + ph);
    return 0.5 + 0.5 * s / kTerms;  // in [0, 1]
  }
  double duration_, t_lo_, t_hi_, p_lo_, p_hi_;
  std::pair<double, double> terms_[2][kTerms];
};

// Knee gait: θ follows the style's knee-flexion curve at the given cadence.
class Gait : public MotionSegment {
 public:
  Gait(std::string style, double duration, double stride_hz)
      : style_(std::move(style)), duration_(duration), stride_hz_(stride_hz) {}
  double duration_s() const override { return duration_; }
  Angles at(double t, const Angles&) const override {
    double phase = std::fmod(t * stride_hz_, 1.0);
    return {knee_gait_deg(style_, phase), 0.0};
  }

 private:
  std::string style_;
  double duration_, stride_hz_;
};

// Periodic Catmull-Rom interpolation through (phase, value) key points.
double periodic_spline(const std::vector<std::pair<double, double>>& k, double phase) {
  const size_t n = k.size();
  size_t i = 0;
  while (i + 1 < n && k[i + 1].first <= phase) ++i;
  auto at = [&](long j) {
    long m = static_cast<long>(n);
    long w = ((j % m) + m) % m;
    double shift = std::floor(static_cast<double>(j) / m);
    return std::make_pair(k[w].first + shift, k[w].second);
  };
  auto p0 = at(static_cast<long>(i) - 1), p1 = at(static_cast<long>(i)), p2 = at(static_cast<long>(i) + 1),
       p3 = at(static_cast<long>(i) + 2);
  const double u = (phase - p1.first) / (p2.first - p1.first);
  const double m1 = (p2.second - p0.second) / (p2.first - p0.first) * (p2.first - p1.first);
  const double m2 = (p3.second - p1.second) / (p3.first - p1.first) * (p2.first - p1.first);
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p1.second + (u3 - 2 * u2 + u) * m1 + (-2 * u3 + 3 * u2) * p2.second +
         (u3 - u2) * m2;
}

}  // namespace

double knee_gait_deg(const std::string& style, double phase) {
  // Key points of sagittal knee flexion over a stride (heel strike at 0):
  // loading-response flexion, mid-stance extension, swing peak.
  static const std::vector<std::pair<double, double>> walk = {
      {0.0, 5}, {0.15, 18}, {0.40, 5}, {0.60, 38}, {0.72, 62}, {0.85, 35}, {0.97, 4}};
  static const std::vector<std::pair<double, double>> jog = {
      {0.0, 15}, {0.15, 38}, {0.35, 20}, {0.55, 60}, {0.70, 88}, {0.85, 50}, {0.97, 14}};
  static const std::vector<std::pair<double, double>> run = {
      {0.0, 20}, {0.12, 42}, {0.30, 22}, {0.50, 75}, {0.65, 105}, {0.82, 60}, {0.97, 18}};
  const auto& k = style == "walk" ? walk : style == "jog" ? jog : run;
  return periodic_spline(k, phase);
}

Angles JointMotion::at(double t) const {
  Angles s = initial_;
  double t0 = 0;
  for (const auto& seg : segments_) {
    const double d = seg->duration_s();
    if (t < t0 + d) return seg->at(t - t0, s);
    s = seg->at(d, s);
    t0 += d;
  }
  return s;
}

double JointMotion::duration_s() const {
  double d = 0;
  for (const auto& s : segments_) d += s->duration_s();
  return d;
}

JointMotion parse_motion(const YamlContext& y, const YAML::Node& list, const std::string& key,
                         int dof, unsigned long seed) {
  if (!list.IsSequence() || list.size() == 0) y.fail(list, key, "expected a list of motion segments");
  std::vector<std::shared_ptr<MotionSegment>> segs;
  Angles initial;
  bool have_initial = false;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node& item = list[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!item.IsMap() || item.size() != 1)
      y.fail(item, k, "expected one of sweep, hold, random, gait, raise");
    const std::string type = item.begin()->first.Scalar();
    const YAML::Node p = item.begin()->second;
    const std::string kk = k + "." + type;
    auto num = [&](const char* name) { return y.number(y.child(p, name, kk + "." + name), kk + "." + name); };
    auto num_or = [&](const char* name, double d) { return y.number_or(p, name, kk + "." + name, d); };
    auto positive = [&](const char* name, double v) {
      if (!(v > 0)) y.fail(p[name], kk + "." + name, "must be > 0");
      return v;
    };
    auto seconds = [&](const char* name) { return y.seconds(y.child(p, name, kk + "." + name), kk + "." + name); };
    auto cycles = [&] {
      return p["cycles"] ? static_cast<int>(y.integer(p["cycles"], kk + ".cycles", 1, limits::kMaxCycles)) : 1;
    };
    std::shared_ptr<MotionSegment> seg;
    Angles first;
    if (type == "sweep") {
      y.check_keys(p, kk, {"from_deg", "from_phi_deg", "to_deg", "to_phi_deg", "period_s", "cycles"});
      Angles a{num("from_deg"), num_or("from_phi_deg", 0)}, b{num("to_deg"), num_or("to_phi_deg", 0)};
      const double period = seconds("period_s");
      seg = std::make_shared<Sweep>(a, b, period, cycles());
      first = a;
    } else if (type == "hold") {
      y.check_keys(p, kk, {"theta_deg", "phi_deg", "duration_s", "ramp_s"});
      Angles s{num("theta_deg"), num_or("phi_deg", 0)};
      seg = std::make_shared<Hold>(s, seconds("duration_s"), num_or("ramp_s", 0));
      first = s;
    } else if (type == "random") {
      y.check_keys(p, kk, {"duration_s", "theta_min_deg", "theta_max_deg", "phi_min_deg", "phi_max_deg", "max_hz"});
      const double lo = num("theta_min_deg"), hi = num("theta_max_deg");
      if (hi < lo) y.fail(p["theta_max_deg"], kk + ".theta_max_deg", "below theta_min_deg");
      const double plo = num_or("phi_min_deg", 0), phi = num_or("phi_max_deg", 0);
      if (phi < plo) y.fail(p["phi_max_deg"], kk + ".phi_max_deg", "below phi_min_deg");
      const double max_hz = positive("max_hz", num_or("max_hz", 0.3));
      auto r = std::make_shared<RandomMotion>(seconds("duration_s"), lo, hi, plo, phi,
                                              max_hz, seed * 7919 + i);
      first = r->at(0, {});
      seg = r;
    } else if (type == "gait") {
      if (dof != 1) y.fail(item, kk, "gait is for 1-DoF (knee) joints");
      y.check_keys(p, kk, {"style", "duration_s", "stride_hz"});
      const std::string style = y.string(y.child(p, "style", kk + ".style"), kk + ".style");
      if (style != "walk" && style != "jog" && style != "run")
        y.fail(p["style"], kk + ".style", "must be walk, jog or run (got '" + style + "')");
      const double def_hz = style == "walk" ? 0.9 : style == "jog" ? 1.3 : 1.5;
      seg = std::make_shared<Gait>(style, seconds("duration_s"),
                                   positive("stride_hz", num_or("stride_hz", def_hz)));
      first = {knee_gait_deg(style, 0), 0};
    } else if (type == "raise") {
      if (dof != 2) y.fail(item, kk, "raise is for 2-DoF joints");
      y.check_keys(p, kk, {"plane", "from_deg", "to_deg", "period_s", "cycles", "theta_deg"});
      const std::string plane = y.string(y.child(p, "plane", kk + ".plane"), kk + ".plane");
      const double from = num("from_deg"), to = num("to_deg");
      const double period = seconds("period_s");
      Angles a, b;
      if (plane == "frontal") {
        a = {from, 0}, b = {to, 0};
      } else if (plane == "sagittal") {
        a = {from, 90}, b = {to, 90};
      } else if (plane == "transverse") {
        const double th = num_or("theta_deg", 70);
        a = {th, from}, b = {th, to};
      } else {
        y.fail(p["plane"], kk + ".plane", "must be frontal, sagittal or transverse");
      }
      seg = std::make_shared<Sweep>(a, b, period, cycles());
      first = a;
    } else {
      y.fail(item, k, "unknown motion '" + type + "' (sweep, hold, random, gait, raise)");
    }
    if (!have_initial) initial = first, have_initial = true;
    segs.push_back(seg);
  }
  return JointMotion(std::move(segs), initial);
}

}  // namespace magdot::sim
