#pragma once
// Each verb of SPEC §5 lives in its own file and registers a CLI11
// subcommand; its callback does the work and throws magdot::Error on bad input.
#include <CLI/CLI.hpp>

namespace magdot::cli {

void add_rig_verb(CLI::App& app);
void add_recording_verb(CLI::App& app);
void add_simulate_verb(CLI::App& app);
void add_crlb_verb(CLI::App& app);
void add_place_verb(CLI::App& app);
void add_calibrate_verb(CLI::App& app);
void add_track_verbs(CLI::App& app);
void add_echo_verb(CLI::App& app);
void add_health_verb(CLI::App& app);
void add_security_verb(CLI::App& app);
void add_record_verb(CLI::App& app);
void add_export_verb(CLI::App& app);
void add_plot_verb(CLI::App& app);
void add_view_verb(CLI::App& app);

}  // namespace magdot::cli
