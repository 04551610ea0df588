#include "acquisition/serial/unit_clocks.h"

#include <algorithm>
#include <cmath>

namespace magdot::acquisition::serial {

void UnitClocks::Fit::add(double x, double y) {
  x -= x0, y -= y0;
  n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  span = std::max(span, x);
}

double UnitClocks::Fit::rate() const {
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : 1.0;
}

void UnitClocks::Fit::envelope(double x, double y, double b) {
  if (n <= 1 || y - b * x < ey - b * ex) ex = x, ey = y;
}

double UnitClocks::Fit::host_at(double x, double b) const { return ey + b * (x - ex); }

double UnitClocks::align(const std::string& unit, uint64_t unit_us, double host_s) {
  const double x = static_cast<double>(unit_us) * 1e-6;
  if (reference_.empty()) reference_ = unit;
  Fit& f = fits_[unit];
  if (!f.started) {
    f.started = true;
    f.x0 = x, f.y0 = host_s;
  }
  Fit& ref = fits_[reference_];
  // A late arrival is left out of the fit once the fit can tell it is late.
  const double b_own = f.trusted() ? f.rate() : (ref.trusted() ? ref.rate() : 1.0);
  if (!f.trusted() || host_s - f.host_at(x, b_own) < kLateArrival_s) f.add(x, host_s);
  f.envelope(x, host_s, f.trusted() ? f.rate() : b_own);
  double t;
  if (unit == reference_) {
    t = x;
  } else {
    const double b_ref = ref.trusted() ? ref.rate() : 1.0;
    const double b = f.trusted() ? f.rate() : b_ref;
    // Host time of this stamp, then the reference unit's time at that host time.
    const double host = f.host_at(x, b);
    t = ref.ex + (host - ref.ey) / b_ref;
  }
  // The fit moves as it learns: a unit's times still never go back.
  t = std::max(t, std::nextafter(f.last_t, 1e300));
  f.last_t = t;
  return t;
}

double UnitClocks::drift_ppm(const std::string& unit) const {
  const auto it = fits_.find(unit), ref = fits_.find(reference_);
  if (it == fits_.end() || ref == fits_.end() || !it->second.trusted() || !ref->second.trusted()) return 0.0;
  // Host seconds per unit second: a fast unit clock has the smaller rate.
  return (ref->second.rate() / it->second.rate() - 1.0) * 1e6;
}

}  // namespace magdot::acquisition::serial
