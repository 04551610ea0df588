#pragma once
// What became of every sample a service handled (docs/services.md,
// "Nothing lost without being counted"), the sequence check that finds what
// never came, and magdot/status: about once a second and when the service
// stops, with the same counts as one line on stderr at the end.
#include <chrono>
#include <map>
#include <string>

#include "common/recording.h"
#include "common/sequence_gaps.h"
#include "common/rig.h"
#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"

namespace magdot::dds {

using Count = magdot::Count;
using magdot::SequenceGaps;

// Each received sample ends in exactly one bucket: published (it gave its
// own output), consumed (used without an output of its own: a partner
// frame, a reading the skeleton took), refused (bad input, by reason),
// dropped (queue overflow, left at a stop, older than what is held) or lost
// after receipt (no partner, no solution, not sent). Lost before receipt
// (sequence gaps, what the middleware reported lost or rejected) and what
// downstream never acknowledged are counted too, outside that balance.
struct Counters {
  Count received = 0;
  Count published = 0;
  Count consumed = 0;
  std::map<std::string, Count> refused_by, dropped_by;
  std::map<std::string, Count> lost_after;   // received, then lost: unpaired, unsolved, unsent
  std::map<std::string, Count> lost_before;  // never received: gap, middleware, rejected
  Count unacknowledged = 0;                  // published, not acknowledged by a reader at the stop
  // false where the outputs are not one per input (the body model's
  // skeletons): its inputs end as consumed instead.
  bool published_balances = true;
  std::string last_error;
  int64_t stream_stamp_ns = 0;  // newest frame time handled
  Count sessions = 0;           // upstream sessions seen
  // What a source's lines noticed that are not samples (a serial link's
  // CRC errors and resynchronisations): reported, outside the balance.
  std::map<std::string, Count> link;
  // The input's transit, its writer's time stamp to arrival (µs; -1: none).
  double latency_p50_us = -1, latency_p99_us = -1;

  // Counts a refused sample under `reason`: the message is kept as
  // last_error, the first few also go to stderr, one line each, so a bad
  // stream does not flood it.
  void refuse(const std::string& service, const std::string& reason, const std::string& message);
  Count refused() const;
  Count dropped() const;
  Count lost() const;  // before and after receipt, and unacknowledged
  // Received samples in no bucket: 0 when every sample is accounted for.
  long long unaccounted() const;
};

// A unit frame from `topic`, taken in: its sequence number checked within
// its unit's stream (an unknown unit has none), then the frame against the
// rig (from_msg). Throws Error naming the field (key "seq" for a jump) when
// refused; a refused frame of a known unit still counts as come.
UnitFrame accept_frame(const msg::UnitFrame& m, const Rig& rig, SequenceGaps& gaps, const std::string& topic);

// Counts a service's input from its reader: what it handed out, what
// overflowed its queue or was left at the stop, what the middleware
// reported lost or rejected, and the gaps `gaps` found (under `gap_key`).
template <typename PubSub>
void count_input(Counters& c, const Reader<PubSub>& in, const SequenceGaps& gaps, const std::string& gap_key = "gap") {
  c.lost_before[gap_key] = gaps.missing();
  c.lost_before["middleware"] = static_cast<Count>(in.lost());
  c.lost_before["rejected"] = static_cast<Count>(in.rejected());
  c.lost_before["oversize"] = static_cast<Count>(middleware_oversize());
  c.dropped_by["overflow"] = static_cast<Count>(in.overflowed());
  c.received = static_cast<Count>(in.popped()) + c.dropped_by["overflow"] + c.dropped_by["at stop"];
  c.sessions = gaps.sessions();
}

// The input's transit times into `c`, for the final counts (a sort of
// what the reader kept: not for every step).
template <typename PubSub>
void count_latency(Counters& c, const Reader<PubSub>& in) {
  c.latency_p50_us = in.latency_us(0.5);
  c.latency_p99_us = in.latency_us(0.99);
}

// A DDS Security handshake still unfinished this long after its peer was
// seen is told on stderr: authentication takes well under a second here.
inline constexpr std::chrono::seconds kHandshakeStall{10};
// Tells on stderr, once each, of the node's peers whose handshake has not
// finished kHandshakeStall after they were seen (StatusReporter::tick, and
// a wait for readers, every second).
void tell_stalled_handshakes(const Node& node);

class StatusReporter {
 public:
  StatusReporter(Node& node, const std::string& service);
  // Publishes when a second has passed since the last report; tells, once
  // each, of a peer whose handshake has not finished after kHandshakeStall.
  void tick(const Counters& c);
  // Publishes now, waits a little for it to be acknowledged, and prints the
  // counts to stderr.
  void final(const Counters& c);

 private:
  void publish(const Counters& c);

  std::string service_;
  Writer<msg::StatusPubSubType> writer_;
  std::chrono::steady_clock::time_point start_, last_;
  Count last_published_ = 0;
};

// "<service>: received=N published=N consumed=N dropped=N refused=N lost=N
// [lost.gap=N …] unaccounted=N": one line, key=value, for people and scripts.
std::string format_counters(const std::string& service, const Counters& c);

// A service's health from its last magdot/status (`magdot health`, the
// containers' healthcheck): healthy when the status is at most `max_age_s`
// old at `now_ns` (wall clock, as the status is stamped) and its counts show
// no loss (lost and dropped both 0); `reason` says why not.
struct Health {
  bool healthy = false;
  double age_s = 0.0;
  std::string reason;
};
Health assess_health(const msg::Status& s, int64_t now_ns, double max_age_s);

}  // namespace magdot::dds
