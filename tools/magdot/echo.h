#pragma once
// magdot echo's options, shared by its CSV writers (echo_verb.cpp) and its
// MCAP recorder (echo_mcap.cpp).
#include <string>
#include <vector>

namespace magdot::cli {

struct EchoOpts {
  std::string topic, out = "-";
  std::vector<std::string> topics;  // every TOPIC given (one for CSV)
  std::string format = "csv", rig;  // --format, --rig (MCAP: /joint_states and /tf of the skeleton)
  long count = 0;
  double idle_s = 0, timeout_s = 0, reorder_window_s = 5.0;
  int domain = -1;
};

// Records o.topics into the MCAP file o.out; returns the samples taken.
long echo_mcap(const EchoOpts& o);

}  // namespace magdot::cli
