#pragma once
// What every service main shares: the common options, error handling with
// one-line reasons and exit codes like the magdot tool's, and the signals.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <functional>
#include <string>

#include "dds/status.h"

namespace magdot::dds {

// The Linux scheduling policy of a service's threads (--sched).
enum class Scheduling { kNormal, kBatch };

struct ServiceOptions {
  int domain = -1;           // -1: MAGDOT_DOMAIN, else 0
  int wait_subscribers = 0;  // readers to wait for before taking input
  double wait_timeout_s = 30.0;
  // Batch: a thread woken by a sample does not preempt the thread that
  // wrote it, so the writer sends its burst (the 20 units' frames of an
  // instant) before the reader runs, and the reader takes the burst in
  // one wake-up instead of one a sample (docs/performance.md).
  Scheduling sched = Scheduling::kBatch;
};

// Adds --domain, --wait-subscribers, --wait-timeout and --sched to `app`.
void add_service_options(CLI::App& app, ServiceOptions& o);
// --domain into `domain` (0..kMaxDomain; -1 leaves it to $MAGDOT_DOMAIN).
void add_domain_option(CLI::App& app, int& domain);
// One line on stderr when the process runs without DDS Security: the
// domain is open to anyone who joins it.
void note_security(const std::string& name);
// --security DIR/NAME: the identity of `magdot security add` (sets
// MAGDOT_SECURITY, which every participant of the process then uses).
void add_security_option(CLI::App& app);

// `seen`: what the participant saw of the others (Peers::report).
[[noreturn]] void throw_wait_failed(const ServiceOptions& o, const std::string& topic, const std::string& seen);

// Waits for --wait-subscribers readers of `topic` on `writer`; throws Error
// naming the option, and what was seen on the domain, when they do not
// come within --wait-timeout.
template <typename W>
void wait_for_subscribers(const W& writer, const ServiceOptions& o, const std::string& topic) {
  if (o.wait_subscribers <= 0) return;
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_timeout_s * 1000));
  // A second at a time, so that a handshake that stalls is told while the
  // service waits for the readers it keeps away.
  for (;;) {
    const auto slice = std::min<Clock::duration>(std::chrono::seconds(1), std::max<Clock::duration>(end - Clock::now(), {}));
    if (writer.wait_for_readers(o.wait_subscribers, std::chrono::duration_cast<std::chrono::milliseconds>(slice))) return;
    if (stop_requested() || Clock::now() >= end)
      throw_wait_failed(o, topic, writer.node().peers().report(topic, writer.matched()));
    tell_stalled_handshakes(writer.node());
  }
}

// Puts the calling thread, and every thread it starts from then on, under
// `s` (SCHED_BATCH or SCHED_OTHER, neither needing a privilege); throws
// Error naming --sched when the kernel refuses.
void set_scheduling(Scheduling s);

// Parses, sets the scheduling policy of `o` before any other thread starts,
// installs the signal handlers and runs `body`; returns the exit code: 0, 1
// for bad input (magdot::Error, one line on stderr), CLI11's non-zero code
// for a usage error, 3 for anything else.
int run_service(CLI::App& app, const ServiceOptions& o, int argc, char** argv, const std::function<void()>& body);

}  // namespace magdot::dds
