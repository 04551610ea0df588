#include "common/sequence_gaps.h"

#include <algorithm>

namespace magdot {

bool SequenceGaps::feed(const std::string& stream, Count session, Count seq, Clock::time_point now) {
  auto it = streams_.find(stream);
  if (it == streams_.end() || it->second.session != session) {
    if (it != streams_.end()) carried_ += missing_in(it->second);
    ++sessions_;
    joined_after_ += seq;
    streams_[stream] = Span{session, seq, seq, 1, now};
    return true;
  }
  Span& s = it->second;
  if (seq > s.newest) {
    // At most what the source could have sent since the newest came, plus
    // what a queue may lose at once; computed without overflow.
    const double elapsed = std::chrono::duration<double>(now - s.newest_at).count();
    const double allowed = static_cast<double>(kMaxBurst) + kMaxRateHz * std::max(0.0, elapsed);
    if (static_cast<double>(seq - s.newest) > allowed) return false;
    s.newest = seq;
    s.newest_at = now;
  } else {
    ++reordered_;
    s.first = std::min(s.first, seq);
  }
  ++s.received;
  return true;
}

Count SequenceGaps::missing() const {
  Count n = carried_;
  for (const auto& [stream, s] : streams_) n += missing_in(s);
  return n;
}

}  // namespace magdot
