#pragma once
// The units' clocks onto one time base. Every unit stamps its frames with
// its own microsecond clock, which starts at its power-on and runs a few
// hundred ppm fast or slow; the host receives all of them on one clock.
// A frame's receive time is its unit's clock mapped by a straight line
// (offset and rate) plus a delay that is never negative, so each unit's
// line is the lower envelope of its (stamp, receive time) points: the
// linear-programming estimate of clock skew (Moon, Skelly and Towsley,
// INFOCOM 1999), the edge of their lower convex hull above the mean stamp.
// Frames held up on the way (a backlog when the port opens, a loaded host)
// lie above it and do not pull it. Every frame is then put on the time base
// of the reference unit (the one on the first line): its own clock, to which every
// other unit's is mapped through the host's. So the pairing of units stays
// right however far their clocks drift apart, and the result does not
// depend on how fast the host's clock runs against the units' (an emulator
// at 10× speed).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace magdot::acquisition::serial {

class UnitClocks {
 public:
  // A unit's line needs this span of its clock before its rate is trusted;
  // until then the unit is taken to run at the reference's rate.
  static constexpr double kMinSpan_s = 1.0;
  // The most two units' clocks may differ in rate (an RC oscillator's
  // tolerance; crystals keep to 50 ppm): a line that says more is not yet
  // a line, and the unit is taken to run at the reference's rate.
  static constexpr double kMaxDrift = 0.02;
  // Hull points kept per unit (noise keeps a hull to a few dozen; this
  // bounds memory on a pathological stream by forgetting the oldest).
  static constexpr std::size_t kMaxHull = 4096;

  // The unit whose clock is the time base; until one is set, the first unit
  // that align() sees.
  void set_reference(const std::string& unit) { reference_ = unit; }
  // One frame: the unit's stamp (µs) and the host's receive time (s).
  void observe(const std::string& unit, uint64_t unit_us, double host_s);
  // Whether the unit's line and the reference's are trusted.
  bool settled(const std::string& unit) const;
  // A stamp of the unit on the common base (s), with what has been
  // observed so far; a unit's times never go back.
  double to_base(const std::string& unit, uint64_t unit_us);
  // observe() then to_base().
  double align(const std::string& unit, uint64_t unit_us, double host_s) {
    observe(unit, unit_us, host_s);
    return to_base(unit, unit_us);
  }
  // A unit's clock rate against the reference's, in ppm (0 for the
  // reference, or while either line is not yet trusted).
  double drift_ppm(const std::string& unit) const;
  const std::string& reference() const { return reference_; }

 private:
  struct Point {
    double x, y;  // unit seconds, host seconds
  };
  struct Line {
    std::vector<Point> hull;  // lower convex hull, x increasing
    double sx = 0, n = 0, first_x = 0;
    double last_t = -1e300;
    void add(double x, double y);
    bool trusted() const { return hull.size() >= 2 && hull.back().x - first_x >= kMinSpan_s; }
    // The envelope's edge above the mean stamp: its rate (host seconds per
    // unit second) and a point on it.
    double rate() const;
    Point anchor(double rate) const;
    double host_at(double x, double rate) const;
  };

  std::map<std::string, Line> lines_;
  std::string reference_;
};

}  // namespace magdot::acquisition::serial
