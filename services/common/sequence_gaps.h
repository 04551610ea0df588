#pragma once
// The sequence check every stage runs on what it receives (docs/services.md,
// "Nothing lost without being counted"): what never came, from the numbers
// its source gave. Pure logic, so a source without DDS (units on serial
// lines) counts its gaps with it too.
#include <chrono>
#include <map>
#include <string>

#include "common/limits.h"

namespace magdot {

using Count = unsigned long long;

// Samples lost upstream, from sequence numbers per stream (a unit, a joint)
// and session (the run of the source that numbered them): the numbers
// between the first and the newest seen of a session that have not come.
// A new session (a restarted source) closes the old one's account. A jump
// beyond what the source could have sent since its previous sample is
// refused (feed() returns false), not counted as missing: one bad number
// must not make the count jump by 10⁹.
class SequenceGaps {
 public:
  using Clock = std::chrono::steady_clock;
  // Fastest frame rate a source may have (per stream), and the largest
  // burst a queue can lose at once: the plausibility of a jump.
  static constexpr double kMaxRateHz = 100000;
  static constexpr Count kMaxBurst = limits::kMaxQueuedSamples;

  bool feed(const std::string& stream, Count session, Count seq, Clock::time_point now = Clock::now());
  Count missing() const;
  Count reordered() const { return reordered_; }
  Count sessions() const { return sessions_; }
  // Sequence numbers before the first one a session showed here (a stage
  // that joined a stream already running): reported, not lost.
  Count joined_after() const { return joined_after_; }

 private:
  struct Span {
    Count session, first, newest, received;
    Clock::time_point newest_at;
  };
  static Count missing_in(const Span& s) {
    const Count span = s.newest - s.first + 1;
    return span > s.received ? span - s.received : 0;
  }
  std::map<std::string, Span> streams_;
  Count reordered_ = 0, carried_ = 0, sessions_ = 0, joined_after_ = 0;
};

}  // namespace magdot
