// magdot health SERVICE: exits 0 when the service's last magdot/status is
// fresh and its counts show no loss, 1 when it is stale, shows losses or
// never came (the containers' healthcheck, deploy/docker-compose.yml).
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "common/error.h"
#include "common/limits.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

struct HealthOpts {
  std::string service;
  double max_age_s = 5.0, timeout_s = 5.0;
  int domain = -1;
};


void health(const HealthOpts& o) {
  dds::Node node("magdot-health", dds::domain_from_env(o.domain));
  dds::Reader<msg::StatusPubSubType> reader(node, dds::kStatusTopic, dds::Durability::kLatched);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  std::optional<msg::Status> last;
  // The latched sample comes first; a fresh one follows within a second of
  // a running service, so a stale first sample is waited past.
  while (!dds::stop_requested() && std::chrono::steady_clock::now() < deadline) {
    const auto s = reader.pop(std::chrono::milliseconds(100));
    if (!s || s->service().to_string() != o.service) continue;
    last = *s;
    if (dds::assess_health(*last, dds::wall_clock_ns(), o.max_age_s).healthy) break;
  }
  dds::arm_exit_watchdog("magdot health");
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", o.timeout_s);
  if (!last) fail("", 0, o.service, std::string("no status within ") + seconds + " s");
  const dds::Health h = dds::assess_health(*last, dds::wall_clock_ns(), o.max_age_s);
  if (!h.healthy) fail("", 0, o.service, "unhealthy: " + h.reason);
  std::printf("%s: healthy, status %.1f s old, received=%llu published=%llu\n", o.service.c_str(), h.age_s,
              static_cast<unsigned long long>(last->received()), static_cast<unsigned long long>(last->published()));
}

}  // namespace

void add_health_verb(CLI::App& app) {
  auto o = std::make_shared<HealthOpts>();
  auto* cmd = app.add_subcommand("health", "Exit 0 when a service's magdot/status is fresh and shows no loss");
  cmd->add_option("SERVICE", o->service, "The service's status name: acquisition, calibration, tracking, body_model")
      ->required();
  const CLI::Range span(0.001, limits::kMaxDuration_s);  // up to the day any span may take
  cmd->add_option("--max-age", o->max_age_s, "Seconds a status may be old and still count (default 5)")->check(span);
  cmd->add_option("--timeout", o->timeout_s, "Seconds to wait for the status (default 5)")->check(span);
  dds::add_domain_option(*cmd, o->domain);
  dds::add_security_option(*cmd);
  cmd->callback([o] {
    dds::install_signal_handlers();
    dds::enable_exit_watchdog();
    health(*o);
  });
}

}  // namespace magdot::cli
