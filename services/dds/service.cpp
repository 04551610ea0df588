#include "dds/service.h"

#include <sched.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "common/build_info.h"
#include "common/error.h"
#include "dds/node.h"
#include "dds/service_loop.h"

namespace magdot::dds {

void add_security_option(CLI::App& app) {
  app.add_option_function<std::string>(
      "--security", [](const std::string& v) { ::setenv("MAGDOT_SECURITY", v.c_str(), 1); },
      "DDS Security identity DIR/NAME made by `magdot security add` (default: $MAGDOT_SECURITY, else none: "
      "the domain is open)");
}

void add_domain_option(CLI::App& app, int& domain) {
  app.add_option("--domain", domain, "DDS domain id (default: $MAGDOT_DOMAIN, else 0)")
      ->check(CLI::Range(0, client::kMaxDomain));
}

void add_service_options(CLI::App& app, ServiceOptions& o) {
  app.set_version_flag("--version", app.get_name() + " " + build_info::kVersion);
  add_security_option(app);
  add_domain_option(app, o.domain);
  app.add_option("--wait-subscribers", o.wait_subscribers,
                 "Readers of this service's output to wait for before taking input, so that nothing is "
                 "published before anyone listens (default 0: start at once)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait-timeout", o.wait_timeout_s, "Seconds to wait for them before giving up (default 30)")
      ->check(CLI::Range(0.001, 86400.0));
  app.add_option_function<std::string>(
         "--sched", [&o](const std::string& v) { o.sched = v == "normal" ? Scheduling::kNormal : Scheduling::kBatch; },
         "Linux scheduling policy of the service's threads: batch (default: a thread woken by a sample does not "
         "preempt its writer, so a burst of samples is taken in one wake-up; less CPU, and on one CPU (taskset) "
         "the least) or normal (the kernel's default, SCHED_OTHER)")
      ->check(CLI::IsMember({"batch", "normal"}));
}

void set_scheduling(Scheduling s) {
  const sched_param p{};  // priority 0, the only one these policies take
  if (::sched_setscheduler(0, s == Scheduling::kBatch ? SCHED_BATCH : SCHED_OTHER, &p) != 0)
    fail("", 0, "--sched", std::string("the kernel refused the policy: ") + std::strerror(errno));
}

void throw_wait_failed(const ServiceOptions& o, const std::string& topic, const std::string& seen) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", o.wait_timeout_s);
  fail("", 0, "--wait-subscribers",
       "fewer than " + std::to_string(o.wait_subscribers) + " readers of " + topic + " after " + seconds + " s; " +
           seen);
}

int run_service(CLI::App& app, const ServiceOptions& o, int argc, char** argv, const std::function<void()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    set_scheduling(o.sched);  // first: every thread started from here on inherits it
    install_signal_handlers();
    enable_exit_watchdog();
    body();
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", app.get_name().c_str(), e.what());
    return 3;
  }
  return 0;
}

void note_security(const std::string& name) {
  if (const char* sec = std::getenv("MAGDOT_SECURITY"); !sec || !*sec)
    std::fprintf(stderr, "%s: DDS security off: any participant on the domain reads and writes every topic "
                         "(docs/security.md)\n", name.c_str());
}

void run_until_stopped(ServiceNode& s, const std::string& name) {
  note_security(name);
  while (!stop_requested()) s.step(std::chrono::milliseconds(100));
  s.stop(kStopFlushDeadline);
}

}  // namespace magdot::dds
