#pragma once
// Puts unit frames back in time order. The tracking stage pairs each unit's
// frames with its partner's in time order, as a recording gives them; over
// DDS each unit's frames keep their order, but the units' streams may come
// interleaved differently (a reader takes what it holds instance by
// instance), and under load even one unit's frames may come a little out of
// order. A frame is released once every unit has shown a frame at least
// `window_s` after it, or when the buffer is full or flushed (a unit gone
// quiet). The window is the latency paid for order.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/recording.h"

namespace magdot::pipeline {

class TimeOrderBuffer {
 public:
  using Sink = std::function<void(const UnitFrame&)>;
  // `units`: the units whose streams are merged (empty: every unit, learnt
  // as its first frame comes; frames of a unit that joins late may then be
  // late themselves); `window_s`: how far, in
  // frame time, a frame may come behind later ones; `max_pending`: frames
  // held at most before the earliest is released regardless.
  TimeOrderBuffer(const std::vector<std::string>& units, double window_s, size_t max_pending, Sink sink);
  void push(UnitFrame f);
  // Releases everything held, in time order.
  void flush();
  // Releases the frames held at or before `t`, in time order.
  void release_until(double t);
  // The time of the earliest frame held; nullopt when none is.
  std::optional<double> earliest() const;
  // Flushes, then starts afresh: a source started a new session, whose
  // frame times need not follow the old ones.
  void restart();
  size_t pending() const { return held_.size(); }
  // Frames released after a later frame had already gone out (their unit
  // came later than the buffer could wait); the tracking stage counts what
  // they cost.
  long late() const { return late_; }

 private:

  std::map<std::string, double> latest_;  // per unit: the newest time seen
  std::multimap<std::pair<double, long>, UnitFrame> held_;  // by (time, arrival)
  bool learn_;
  double window_s_;
  size_t max_pending_;
  Sink sink_;
  long arrivals_ = 0, late_ = 0;
  double released_t_ = -1e300;
};

}  // namespace magdot::pipeline
