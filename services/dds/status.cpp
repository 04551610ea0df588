#include "dds/status.h"

#include <cstdio>

#include "dds/convert.h"

namespace magdot::dds {

void Counters::refuse(const std::string& service, const std::string& reason) {
  constexpr unsigned long long kPrinted = 20;
  ++errors;
  last_error = reason;
  if (errors <= kPrinted) std::fprintf(stderr, "%s: refused: %s\n", service.c_str(), reason.c_str());
  if (errors == kPrinted) std::fprintf(stderr, "%s: further refusals are counted only\n", service.c_str());
}

StatusReporter::StatusReporter(Node& node, const std::string& service)
    : service_(service),
      writer_(node, kStatusTopic, Durability::kLatched),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  publish(Counters{});  // alive from the start, before any input
}

void StatusReporter::tick(const Counters& c) {
  if (std::chrono::steady_clock::now() - last_ >= std::chrono::seconds(1)) publish(c);
}

void StatusReporter::publish(const Counters& c) {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  msg::Status s;
  s.service(service_);
  s.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
                 .count());
  s.rate_hz(dt > 0 ? static_cast<double>(c.published - last_published_) / dt : 0.0);
  s.received(c.received);
  s.published(c.published);
  s.dropped(c.dropped);
  s.errors(c.errors);
  s.last_error(c.last_error.substr(0, 255));
  writer_.write(s);
  last_ = now;
  last_published_ = c.published;
}

void StatusReporter::final(const Counters& c) {
  publish(c);
  writer_.flush(std::chrono::milliseconds(500));
  std::fprintf(stderr, "%s\n", format_counters(service_, c).c_str());
}

std::string format_counters(const std::string& service, const Counters& c) {
  std::string s = service + ": " + std::to_string(c.received) + " received, " + std::to_string(c.published) +
                  " published, " + std::to_string(c.dropped) + " dropped, " + std::to_string(c.errors) + " errors";
  if (!c.last_error.empty()) s += " (last: " + c.last_error + ")";
  return s;
}

}  // namespace magdot::dds
