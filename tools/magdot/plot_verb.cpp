// magdot plot: the accuracy figures of a replay or a live stream, against
// the truth and the Cramér-Rao bound when given (docs/accuracy.md).
#include <cstdio>

#include "plot/figures.h"
#include "progress.h"
#include "verbs.h"

namespace magdot::cli {

void add_plot_verb(CLI::App& app) {
  auto o = std::make_shared<plot::PlotOptions>();
  auto* c = app.add_subcommand("plot", "Figures of joint angles: traces with σ, errors, drift, bound (PNG and SVG)");
  c->add_option("--angles", o->angles, "Joint angles CSV (magdot replay, magdot echo magdot/joint_angles)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--truth", o->truth, "The truth (magdot simulate's truth.csv): adds the error figures")
      ->check(CLI::ExistingFile);
  c->add_option("--crlb", o->crlb, "The bound per frame (magdot crlb --out): adds the bound figure")
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out_dir, "Directory for the figures (created)")->required();
  c->add_option("--joint", o->joint, "One joint (default: every joint of the angles)");
  c->add_option("--window", o->window_s, "Seconds of the error windows (default: a twentieth of the session, at least 1)")
      ->check(CLI::PositiveNumber);
  c->footer("Per joint: JOINT_theta (and JOINT_phi), and with --truth JOINT_error_vs_angle, JOINT_error_histogram,\n"
            "JOINT_error_windows, with --crlb JOINT_bound; each .png and .svg. Drawn by gnuplot (gnuplot-nox).");
  c->callback([o] {
    Progress progress("plot");
    const auto files = plot::plot_accuracy(*o, [&](double f) { progress.update(f); });
    progress.done();
    std::printf("%s: %zu figures (%zu files)\n", o->out_dir.c_str(), files.size() / 2, files.size());
  });
}

}  // namespace magdot::cli
