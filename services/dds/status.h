#pragma once
// magdot/status: what every service reports about itself, about once a
// second and when it stops, and the same line on stderr at the end.
#include <chrono>
#include <string>

#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"

namespace magdot::dds {

struct Counters {
  unsigned long long received = 0;   // samples taken from the input topics
  unsigned long long published = 0;  // samples written
  unsigned long long dropped = 0;    // received but giving no output, for a counted reason
  unsigned long long errors = 0;     // received but refused (bad input); see last_error
  std::string last_error;

  // Counts a refused sample: every reason is kept as last_error, the first
  // few also go to stderr, one line each, so a bad stream does not flood it.
  void refuse(const std::string& service, const std::string& reason);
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
