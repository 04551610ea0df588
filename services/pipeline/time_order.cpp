#include "pipeline/time_order.h"

#include <algorithm>
#include <limits>

namespace magdot::pipeline {

TimeOrderBuffer::TimeOrderBuffer(const std::vector<std::string>& units, double window_s, size_t max_pending,
                                 Sink sink)
    : learn_(units.empty()),
      window_s_(std::max(0.0, window_s)), max_pending_(std::max<size_t>(1, max_pending)), sink_(std::move(sink)) {
  for (const auto& u : units) latest_[u] = -std::numeric_limits<double>::infinity();
}

void TimeOrderBuffer::release_until(double t) {
  while (!held_.empty() && held_.begin()->first.first <= t) {
    const auto node = held_.extract(held_.begin());
    if (node.key().first < released_t_) ++late_;
    released_t_ = std::max(released_t_, node.key().first);
    sink_(node.mapped());
  }
}

void TimeOrderBuffer::push(UnitFrame f) {
  auto it = latest_.find(f.unit);
  if (it == latest_.end() && learn_) it = latest_.emplace(f.unit, f.t_s).first;
  if (it == latest_.end()) {  // not one of the merged streams: nothing waits for it
    sink_(f);
    return;
  }
  it->second = std::max(it->second, f.t_s);
  const double t = f.t_s;
  held_.emplace(std::make_pair(t, arrivals_++), std::move(f));
  // Every unit is a window past the watermark: nothing earlier should still come.
  double watermark = std::numeric_limits<double>::infinity();
  for (const auto& [unit, latest] : latest_) watermark = std::min(watermark, latest - window_s_);
  release_until(watermark);
  while (held_.size() > max_pending_) release_until(held_.begin()->first.first);
}

void TimeOrderBuffer::flush() { release_until(std::numeric_limits<double>::infinity()); }

std::optional<double> TimeOrderBuffer::earliest() const {
  if (held_.empty()) return std::nullopt;
  return held_.begin()->first.first;
}

void TimeOrderBuffer::restart() {
  flush();
  for (auto& [unit, latest] : latest_) latest = -std::numeric_limits<double>::infinity();
  released_t_ = -1e300;
}

}  // namespace magdot::pipeline
