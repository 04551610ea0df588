#pragma once
// The units' clocks onto one time base. Every unit stamps its frames with
// its own microsecond clock, which starts at its power-on and runs a few
// hundred ppm fast or slow; the host receives all of them on one clock.
// Each unit's clock is fitted against the host's receive times (a straight
// line: its rate by least squares, late arrivals left out; its offset by
// the lower envelope, the frame that came quickest, as a delay is never
// negative), and
// every frame is put on the time base of the reference unit (the first
// unit heard): its own clock, to which every other unit's is mapped
// through the host's. So the pairing of units stays right however far
// their clocks drift apart, and the result does not depend on how fast
// the host's clock runs against the units' (an emulator at 10× speed).
#include <cstdint>
#include <map>
#include <string>

namespace magdot::acquisition::serial {

class UnitClocks {
 public:
  // Receive times this much later than the fit are not fitted: a frame held
  // up on its way (a loaded host) says nothing about the unit's clock.
  static constexpr double kLateArrival_s = 0.02;
  // A fit needs this span of a unit's clock before its rate is trusted;
  // until then the unit is taken to run at the reference's rate.
  static constexpr double kMinSpan_s = 1.0;

  // One frame: the unit's stamp (µs) and the host's receive time (s).
  // Returns the frame's time on the common base (s); a unit's times never
  // go back.
  double align(const std::string& unit, uint64_t unit_us, double host_s);
  // A unit's clock rate against the reference's, in ppm (0 for the reference).
  double drift_ppm(const std::string& unit) const;
  const std::string& reference() const { return reference_; }

 private:
  struct Fit {
    // Host time against unit time, both about the first sample.
    double x0 = 0, y0 = 0;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, span = 0;
    double ex = 0, ey = 0;  // the envelope's point: least delayed under the current rate
    double last_t = -1e300;
    bool started = false;
    void add(double x, double y);
    void envelope(double x, double y, double rate);
    bool trusted() const { return n >= 2 && span >= kMinSpan_s; }
    double rate() const;                   // host seconds per unit second
    double host_at(double x, double rate) const;  // the fitted host time of unit time x
  };

  std::map<std::string, Fit> fits_;
  std::string reference_;
};

}  // namespace magdot::acquisition::serial
