#include "acquisition/serial/unit_clocks.h"

#include <algorithm>
#include <cmath>

namespace magdot::acquisition::serial {

void UnitClocks::Line::add(double x, double y) {
  if (n == 0) first_x = x;
  n += 1, sx += x;
  // Stamps only grow; one that does not is a unit that restarted its clock
  // or a repeat, and says nothing new about the line.
  if (!hull.empty() && x <= hull.back().x) {
    if (x == hull.back().x && y < hull.back().y) hull.back().y = y;
    return;
  }
  auto turns_left = [](const Point& a, const Point& b, const Point& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) > 0;
  };
  const Point p{x, y};
  while (hull.size() >= 2 && !turns_left(hull[hull.size() - 2], hull.back(), p)) hull.pop_back();
  hull.push_back(p);
  if (hull.size() > kMaxHull) hull.erase(hull.begin());
}

double UnitClocks::Line::rate() const {
  if (hull.size() < 2) return 1.0;
  const double mean = sx / n;
  // The edge whose span holds the mean stamp (the ends past either side).
  auto it = std::upper_bound(hull.begin(), hull.end(), mean, [](double m, const Point& p) { return m < p.x; });
  size_t k = it == hull.begin() ? 0 : static_cast<size_t>(it - hull.begin()) - 1;
  k = std::min(k, hull.size() - 2);
  return (hull[k + 1].y - hull[k].y) / (hull[k + 1].x - hull[k].x);
}

UnitClocks::Point UnitClocks::Line::anchor(double b) const {
  // The hull point lowest under slope b: where the line of that slope rests.
  Point best = hull.front();
  for (const Point& p : hull)
    if (p.y - b * p.x < best.y - b * best.x) best = p;
  return best;
}

double UnitClocks::Line::host_at(double x, double b) const {
  const Point a = anchor(b);
  return a.y + b * (x - a.x);
}

void UnitClocks::observe(const std::string& unit, uint64_t unit_us, double host_s) {
  if (reference_.empty()) reference_ = unit;
  lines_[unit].add(static_cast<double>(unit_us) * 1e-6, host_s);
}

bool UnitClocks::settled(const std::string& unit) const {
  const auto it = lines_.find(unit), ref = lines_.find(reference_);
  return it != lines_.end() && ref != lines_.end() && it->second.trusted() && ref->second.trusted();
}

double UnitClocks::to_base(const std::string& unit, uint64_t unit_us) {
  const double x = static_cast<double>(unit_us) * 1e-6;
  Line& f = lines_[unit];
  double t = x;
  if (unit != reference_ && !f.hull.empty()) {
    const Line& ref = lines_[reference_];
    const double b_ref = ref.trusted() ? ref.rate() : 1.0;
    const double own = f.trusted() ? f.rate() : b_ref;
    const double b = std::abs(own / b_ref - 1.0) <= kMaxDrift ? own : b_ref;
    // Host time of this stamp, then the reference unit's time at that host time.
    const double host = f.host_at(x, b);
    const Point a = ref.hull.empty() ? Point{x, host} : ref.anchor(b_ref);
    t = a.x + (host - a.y) / b_ref;
  }
  // The lines move as they learn: a unit's times still never go back.
  t = std::max(t, std::nextafter(f.last_t, 1e300));
  f.last_t = t;
  return t;
}

double UnitClocks::drift_ppm(const std::string& unit) const {
  const auto it = lines_.find(unit), ref = lines_.find(reference_);
  if (it == lines_.end() || ref == lines_.end() || !it->second.trusted() || !ref->second.trusted()) return 0.0;
  // Host seconds per unit second: a fast unit clock has the smaller rate.
  return (ref->second.rate() / it->second.rate() - 1.0) * 1e6;
}

}  // namespace magdot::acquisition::serial
