// magdot localize, replay and eval (SPEC §5); the recording a raw CSV or
// an MCAP file of `magdot echo --format mcap`.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include "common/atomic_file.h"
#include "common/calibration_file.h"
#include "common/error.h"
#include "common/results_csv.h"
#include "dds/mcap_frames.h"
#include "pipeline/pipeline.h"
#include "cli/tracker_options.h"
#include "progress.h"
#include "tracking/evaluation.h"
#include "verbs.h"

namespace magdot::cli {
using pipeline::Pipeline;
using pipeline::PipelineCounts;
using pipeline::format_counts;
namespace {

struct TrackOpts {
  std::string rig, cal, input, out, summary;
  tracking::Method method = tracking::Method::kJoint;
  tracking::LocalizerOptions localizer;
  tracking::SmoothingOptions smoothing;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
};

void add_track_options(CLI::App* cmd, TrackOpts& o, const char* out_help, bool with_method) {
  cmd->add_option("--rig", o.rig, "Rig YAML file")->required();
  cmd->add_option("--cal", o.cal, "Calibration file (magdot calibrate)");
  cmd->add_option("--input", o.input, "Raw recording (session.csv, or an MCAP file with magdot/raw)")->required();
  cmd->add_option("--out", o.out, out_help)->required();
  cmd->add_option("--summary", o.summary,
                  "Also write the counts to this file as one machine-readable line: '<verb>: received=N "
                  "proximal=N pairs=N unpaired=N unsolved=N flagged=N poses=N'");
  cli::add_tracker_options(cmd, o.localizer, with_method ? &o.method : nullptr);
}

void write_summary(const TrackOpts& o, const std::string& verb, const PipelineCounts& c) {
  if (o.summary.empty()) return;
  AtomicFile f(o.summary);
  f.write(pipeline::summary_line(verb, c) + "\n");
  f.commit();
}

constexpr const char* kUncalibrated = " (no --cal: readings used as recorded, own magnet and offsets included)";

}  // namespace

void add_track_verbs(CLI::App& app) {
  auto lo = std::make_shared<TrackOpts>();
  auto* loc = app.add_subcommand("localize", "Localise every partner magnet in every frame (poses CSV)");
  add_track_options(loc, *lo, "Magnet poses CSV to write", false);
  loc->callback([lo] {
    const Rig rig = load_rig(lo->rig);
    std::optional<calibration::Calibration> cal;
    if (!lo->cal.empty()) cal = calibration::load_calibration(lo->cal);
    Pipeline p(rig, cal ? &*cal : nullptr, tracking::Method::kJoint, lo->localizer);
    Progress progress("localize");
    const auto source = dds::open_frame_source(lo->input, rig);
    const PipelineCounts c = p.localize(*source, lo->out, [&](double f) { progress.update(f); });
    progress.done();
    std::printf("%s: %s%s\n", lo->out.c_str(), format_counts(c).c_str(), cal ? "" : kUncalibrated);
    write_summary(*lo, "localize", c);
  });

  auto ro = std::make_shared<TrackOpts>();
  auto* rep = app.add_subcommand("replay", "Track every joint of a recording (joint angles CSV)");
  add_track_options(rep, *ro, "Joint angles CSV to write", true);
  cli::add_smoothing_options(rep, ro->smoothing, true, true);
  rep->add_option("--threads", ro->threads,
                  "Track the joints on this many threads (default: every core, here " +
                      std::to_string(ro->threads) + "); the output is the same for any number")
      ->check(CLI::Range(1u, 256u));
  rep->callback([ro] {
    const Rig rig = load_rig(ro->rig);
    std::optional<calibration::Calibration> cal;
    if (!ro->cal.empty()) cal = calibration::load_calibration(ro->cal);
    Pipeline p(rig, cal ? &*cal : nullptr, ro->method, ro->localizer, ro->smoothing);
    p.set_threads(ro->threads);
    Progress progress("replay");
    const auto source = dds::open_frame_source(ro->input, rig);
    const PipelineCounts c = p.replay(*source, ro->out, [&](double f) { progress.update(f); });
    progress.done();
    std::printf("%s: %s%s\n", ro->out.c_str(), format_counts(c).c_str(), cal ? "" : kUncalibrated);
    for (const auto& [joint, qs] : p.motion_noise()) {
      std::string q;
      char buf[32];
      for (double v : qs) std::snprintf(buf, sizeof buf, "%s%.4g", q.empty() ? "" : ",", v), q += buf;
      std::string windows;
      if (qs.size() > 1)
        std::snprintf(buf, sizeof buf, " in windows of %g s", ro->smoothing.motion_noise_window_s), windows = buf;
      std::printf("%s: %s filter, motion noise %s deg^2/s^3%s%s\n", joint.c_str(),
                  tracking::smoothing_name(ro->smoothing).c_str(), q.c_str(), windows.c_str(),
                  ro->smoothing.motion_noise > 0 ? "" : " (maximum likelihood)");
    }
    write_summary(*ro, "replay", c);
  });

  struct EvalOpts {
    std::string truth, angles;
    double skip = 0;
  };
  auto eo = std::make_shared<EvalOpts>();
  auto* ev = app.add_subcommand("eval", "Compare joint angles with the truth: RMSE, mean, max, coverage");
  ev->add_option("--truth", eo->truth, "Ground truth angles (truth.csv)")->required();
  ev->add_option("--angles", eo->angles, "Joint angles (magdot replay)")->required();
  ev->add_option("--skip", eo->skip, "Leave out the first seconds")
      ->check(CLI::Validator(
          [](std::string& v) {
            const double x = std::strtod(v.c_str(), nullptr);
            return std::isfinite(x) && x >= 0 ? std::string() : "must be a finite number >= 0";
          },
          "SECONDS"));
  ev->callback([eo] {
    const auto e = tracking::evaluate(read_angles(eo->truth), read_angles(eo->angles), eo->skip);
    if (e.empty()) fail(eo->truth, 0, "", "no truth rows");
    std::fputs(tracking::format_evaluation(e).c_str(), stdout);
  });
}

}  // namespace magdot::cli
