#pragma once
// magdot/status: what every service reports about itself, about once a
// second and when it stops, and the same line on stderr at the end.
#include <algorithm>
#include <chrono>
#include <map>
#include <string>

#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"

namespace magdot::dds {

struct Counters {
  unsigned long long received = 0;   // samples taken from the input topics
  unsigned long long published = 0;  // samples written
  unsigned long long dropped = 0;    // missing upstream (sequence gaps), or received but giving no output
  unsigned long long errors = 0;     // received but refused (bad input); see last_error
  std::string last_error;

  // Counts a refused sample: every reason is kept as last_error, the first
  // few also go to stderr, one line each, so a bad stream does not flood it.
  void refuse(const std::string& service, const std::string& reason);
};

// Frames lost upstream, from each unit's sequence numbers (the acquisition
// numbers every unit's frames from 0; calibration keeps them): the numbers
// between the first and the newest seen that have not come. Frames that
// come after a later one of their unit are counted apart; once they come
// they are no longer missing.
class SequenceGaps {
 public:
  void feed(const std::string& unit, unsigned long long seq) {
    auto [it, fresh] = units_.try_emplace(unit, Span{seq, seq, 0});
    Span& s = it->second;
    if (!fresh && seq == 0 && s.first == 0) {  // a second 0: the source started again; close the old span
      carried_ += missing_in(s);
      s = Span{0, 0, 0};
      fresh = true;
    }
    if (!fresh && seq < s.newest) ++reordered_;
    s.first = std::min(s.first, seq);
    s.newest = std::max(s.newest, seq);
    ++s.received;
  }
  unsigned long long missing() const {
    unsigned long long n = carried_;
    for (const auto& [unit, s] : units_) n += missing_in(s);
    return n;
  }
  unsigned long long reordered() const { return reordered_; }

 private:
  struct Span {
    unsigned long long first, newest, received;
  };
  static unsigned long long missing_in(const Span& s) {
    const unsigned long long span = s.newest - s.first + 1;
    return span > s.received ? span - s.received : 0;
  }
  std::map<std::string, Span> units_;
  unsigned long long reordered_ = 0, carried_ = 0;
};

class StatusReporter {
 public:
  StatusReporter(Node& node, const std::string& service);
  // Publishes when a second has passed since the last report.
  void tick(const Counters& c);
  // Publishes now and prints the counts to stderr.
  void final(const Counters& c);

 private:
  void publish(const Counters& c);

  std::string service_;
  Writer<msg::StatusPubSubType> writer_;
  std::chrono::steady_clock::time_point start_, last_;
  unsigned long long last_published_ = 0;
};

std::string format_counters(const std::string& service, const Counters& c);

}  // namespace magdot::dds
