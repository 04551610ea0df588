#pragma once
// magdot echo's options, shared by its CSV writers (echo_verb.cpp) and its
// MCAP recorder (echo_mcap.cpp).
#include <chrono>
#include <string>
#include <vector>

#include "dds/node.h"

namespace magdot::cli {

struct EchoOpts {
  std::string topic, out = "-";
  std::vector<std::string> topics;  // every TOPIC given (one for CSV)
  std::string format = "csv", rig;  // --format, --rig (MCAP: /joint_states and /tf of the skeleton)
  long count = 0;
  double idle_s = 0, timeout_s = 0, reorder_window_s = 5.0;
  int domain = -1;
};

// When a recorder stops taking samples: --count are in, --idle seconds
// passed without one (after the first), --timeout seconds in all, or a
// signal came.
class EchoStop {
 public:
  explicit EchoStop(const EchoOpts& o) : o_(o) {}
  bool reached(long taken) const {
    const auto now = std::chrono::steady_clock::now();
    return dds::stop_requested() || (o_.count > 0 && taken >= o_.count) ||
           (o_.timeout_s > 0 && now - start_ > std::chrono::duration<double>(o_.timeout_s)) ||
           (o_.idle_s > 0 && taken > 0 && now - last_ > std::chrono::duration<double>(o_.idle_s));
  }
  void took() { last_ = std::chrono::steady_clock::now(); }

 private:
  const EchoOpts& o_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

// The status and the calibration are latched (the last sample waits for a
// late reader); the streams are not.
inline dds::Durability echo_durability(const std::string& topic) {
  return topic == dds::kCalibrationTopic || topic == dds::kStatusTopic ? dds::Durability::kLatched
                                                                       : dds::Durability::kStream;
}

// Records o.topics into the MCAP file o.out; returns the samples taken.
long echo_mcap(const EchoOpts& o);

}  // namespace magdot::cli
