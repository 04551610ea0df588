// magdot: the offline tools of SPEC §5, composing the same stage libraries the
// DDS services run.
#include <csignal>
#include <cstdio>
#include <exception>

#include "common/build_info.h"
#include "common/error.h"
#include "verbs.h"

int main(int argc, char** argv) {
  // A file-size limit then fails the write (EFBIG), named like a full disk,
  // instead of killing the process half-way.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"MagDot: drift-free joint-angle tracking with magnets (offline tools)", "magdot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("magdot ") + magdot::build_info::kVersion);
  // A usage error is one line too, as every other refusal.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "magdot: " + std::string(e.what()) + " (magdot --help for usage)\n";
  });
  magdot::cli::add_rig_verb(app);
  magdot::cli::add_recording_verb(app);
  magdot::cli::add_simulate_verb(app);
  magdot::cli::add_crlb_verb(app);
  magdot::cli::add_place_verb(app);
  magdot::cli::add_calibrate_verb(app);
  magdot::cli::add_track_verbs(app);
  magdot::cli::add_echo_verb(app);
  magdot::cli::add_health_verb(app);
  magdot::cli::add_security_verb(app);
  magdot::cli::add_record_verb(app);
  magdot::cli::add_export_verb(app);
  magdot::cli::add_plot_verb(app);
  magdot::cli::add_view_verb(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const magdot::Error& e) {
    std::fprintf(stderr, "magdot: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magdot: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
