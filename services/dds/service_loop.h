#pragma once
// The loop every downstream service shares: take what came, handle it,
// report, and at a stop flush within a deadline, count what is left and
// make sure the process ends even if the middleware does not let go.
#include <chrono>
#include <string>

#include "dds/status.h"

namespace magdot::dds {

// Deadlines of a stop: the flush after a signal, and after the end of a
// source's input (downstream may still be taking the last samples).
inline constexpr std::chrono::milliseconds kStopFlushDeadline{2000};
inline constexpr std::chrono::milliseconds kEndOfInputFlushDeadline{10000};

// A service as the tests drive it: step() handles the input that comes
// within `timeout` (and the service's timers), stop() flushes within
// `deadline`, counts every sample left and reports the final status.
class ServiceNode {
 public:
  virtual ~ServiceNode() = default;
  virtual void step(std::chrono::milliseconds timeout) = 0;
  virtual void stop(std::chrono::milliseconds deadline) = 0;
  virtual const Counters& counters() const = 0;
};

// Steps `s` until a signal, then stops it (its final status arms the exit
// watchdog, in a service process).
void run_until_stopped(ServiceNode& s, const std::string& name);

}  // namespace magdot::dds
