#include "dds/status.h"

#include <algorithm>
#include <cstdio>

#include "common/error.h"
#include "dds/convert.h"

namespace magdot::dds {
namespace {

Count sum(const std::map<std::string, Count>& m) {
  Count n = 0;
  for (const auto& [k, v] : m) n += v;
  return n;
}

void append_by(std::string& s, const char* what, const std::map<std::string, Count>& m) {
  for (const auto& [k, v] : m)
    if (v > 0) s += std::string(" ") + what + "." + k + "=" + std::to_string(v);
}

}  // namespace

void Counters::refuse(const std::string& service, const std::string& reason, const std::string& message) {
  constexpr Count kPrinted = 20;
  ++refused_by[reason.empty() ? "input" : reason];
  last_error = message;
  const Count n = refused();
  if (n <= kPrinted) std::fprintf(stderr, "%s: refused: %s\n", service.c_str(), message.c_str());
  if (n == kPrinted) std::fprintf(stderr, "%s: further refusals are counted only\n", service.c_str());
}

Count Counters::refused() const { return sum(refused_by); }
Count Counters::dropped() const { return sum(dropped_by); }
Count Counters::lost() const { return sum(lost_after) + sum(lost_before) + unacknowledged; }

long long Counters::unaccounted() const {
  const Count ended = (published_balances ? published : 0) + consumed + refused() + dropped() + sum(lost_after);
  return static_cast<long long>(received) - static_cast<long long>(ended);
}

UnitFrame accept_frame(const msg::UnitFrame& m, const Rig& rig, SequenceGaps& gaps, const std::string& topic) {
  const std::string unit = m.unit().to_string();
  if (rig.find_unit(unit) && !gaps.feed(unit, m.session(), m.seq()))
    fail(topic, 0, "seq", "unit " + unit + ": sequence number " + std::to_string(m.seq()) +
                              " jumps further than the unit could have sent");
  return from_msg(m, rig, topic);
}


StatusReporter::StatusReporter(Node& node, const std::string& service)
    : service_(service),
      writer_(node, kStatusTopic, Durability::kLatched),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  publish(Counters{});  // alive from the start, before any input
}

void StatusReporter::tick(const Counters& c) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return;
  publish(c);
  tell_stalled_handshakes(writer_.node());
}

void tell_stalled_handshakes(const Node& node) {
  for (const std::string& peer : node.peers().stalled_handshakes(std::chrono::steady_clock::now(), kHandshakeStall))
    std::fprintf(stderr,
                 "%s: the DDS Security handshake with %s has not finished after %lld s: no data flows between "
                 "them (restart one of the two: docs/security.md)\n",
                 node.name().c_str(), peer.c_str(), static_cast<long long>(kHandshakeStall.count()));
}

void StatusReporter::publish(const Counters& c) {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  msg::Status s;
  s.service(service_);
  s.stamp_ns(wall_clock_ns());
  s.rate_hz(dt > 0 ? static_cast<double>(c.published - last_published_) / dt : 0.0);
  s.received(c.received);
  s.published(c.published);
  s.consumed(c.consumed);
  s.dropped(c.dropped());
  s.refused(c.refused());
  s.lost(c.lost());
  s.last_error(c.last_error.substr(0, 255));
  s.stream_stamp_ns(c.stream_stamp_ns);
  s.sessions(c.sessions);
  writer_.write(s);
  last_ = now;
  last_published_ = c.published;
}

void StatusReporter::final(const Counters& c) {
  publish(c);
  writer_.flush(std::chrono::milliseconds(500));
  std::fprintf(stderr, "%s\n", format_counters(service_, c).c_str());
  std::fflush(stderr);
  arm_exit_watchdog(service_);
}

Health assess_health(const msg::Status& s, int64_t now_ns, double max_age_s) {
  Health h;
  h.age_s = static_cast<double>(now_ns - s.stamp_ns()) * 1e-9;
  char buf[160];
  if (h.age_s > max_age_s) {
    std::snprintf(buf, sizeof buf, "status %.1f s old (stale beyond %.1f s)", h.age_s, max_age_s);
    h.reason = buf;
  } else if (s.lost() > 0 || s.dropped() > 0) {
    std::snprintf(buf, sizeof buf, "lost=%llu dropped=%llu", static_cast<unsigned long long>(s.lost()),
                  static_cast<unsigned long long>(s.dropped()));
    h.reason = buf;
  } else {
    h.healthy = true;
  }
  return h;
}

std::string format_counters(const std::string& service, const Counters& c) {
  std::string s = service + ": received=" + std::to_string(c.received) + " published=" + std::to_string(c.published) +
                  " consumed=" + std::to_string(c.consumed) + " dropped=" + std::to_string(c.dropped()) +
                  " refused=" + std::to_string(c.refused()) + " lost=" + std::to_string(c.lost());
  append_by(s, "dropped", c.dropped_by);
  append_by(s, "refused", c.refused_by);
  append_by(s, "lost", c.lost_after);
  append_by(s, "lost", c.lost_before);
  if (c.unacknowledged > 0) s += " lost.unacknowledged=" + std::to_string(c.unacknowledged);
  append_by(s, "link", c.link);
  if (c.latency_p50_us >= 0)
    s += " latency.p50_us=" + std::to_string(std::lround(c.latency_p50_us)) +
         " latency.p99_us=" + std::to_string(std::lround(c.latency_p99_us));
  s += " unaccounted=" + std::to_string(c.unaccounted());
  if (!c.last_error.empty()) s += " (last refusal: " + c.last_error + ")";
  return s;
}

}  // namespace magdot::dds
