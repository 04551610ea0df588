// magdot echo TOPIC: subscribes to one topic of SPEC §6 and writes what
// arrives as CSV: joint angles in the replay format (so `magdot eval` reads
// a live stream), unit frames as a raw recording (so `magdot replay` reads
// them), magnet poses, skeleton segments, status lines.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/recording.h"
#include "common/results_csv.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"
#include "pipeline/time_order.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "echo.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

std::string no_commas(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n') c = ';';
  return s;
}

// The summary's fields of the samples that never came.
std::string gap_counts(const dds::SequenceGaps& g) {
  return "missing=" + std::to_string(g.missing()) + " sessions=" + std::to_string(g.sessions());
}


// Takes samples until --count are in, --idle seconds pass without one (after
// the first), --timeout seconds pass in all, or a signal; then `done`
// completes the output while the participant still stands (its teardown
// may be cut short by the exit watchdog) and returns the topic's own counts
// ("missing=N sessions=N", or nothing). Returns how many; the last line is
// the machine-readable summary, in the services' form: "echo: received=N
// unwritten=N dropped=N lost.middleware=N lost.rejected=N lost.oversize=N …".
template <typename PubSub, typename Write, typename Done>
long take(const EchoOpts& o, Write write, Done done) {
  dds::Node node("magdot-echo", dds::domain_from_env(o.domain));
  dds::Reader<PubSub> reader(node, o.topic, echo_durability(o.topic));
  EchoStop stop(o);
  long n = 0;
  bool told_matched = false;
  while (!stop.reached(n)) {
    // Said once, on standard output unless the samples go there: a
    // recorder started before its writers tells when it hears one, so that
    // what starts them can wait for that rather than for a while.
    if (!told_matched && reader.matched() > 0) {
      std::FILE* to = o.out == "-" ? stderr : stdout;
      std::fprintf(to, "magdot echo: matched a writer of %s\n", o.topic.c_str());
      std::fflush(to);
      told_matched = true;
    }
    auto s = reader.pop(std::chrono::milliseconds(50));
    if (!s) continue;
    write(*s);
    ++n;
    stop.took();
  }
  // Nothing taken from the middleware goes unsaid: what a stop left queued,
  // what overflowed the queue, what the middleware lost or rejected.
  const long left = static_cast<long>(reader.pending());
  if (left > 0) std::fprintf(stderr, "magdot echo: %ld samples left unwritten at the stop\n", left);
  if (reader.overflowed() > 0)
    std::fprintf(stderr, "magdot echo: %ld samples dropped (queue overflow)\n", reader.overflowed());
  if (reader.lost() + reader.rejected() > 0)
    std::fprintf(stderr, "magdot echo: %ld samples lost and %ld rejected by the middleware on %s\n", reader.lost(),
                 reader.rejected(), o.topic.c_str());
  dds::flush_middleware_log();
  if (dds::middleware_oversize() > 0)
    std::fprintf(stderr, "magdot echo: %ld samples beyond their type's bounds dropped by the middleware\n",
                 dds::middleware_oversize());
  const std::string own = done();
  std::fprintf(stderr, "magdot echo: %ld samples from %s\n", n, o.topic.c_str());
  std::fprintf(stderr, "echo: received=%ld unwritten=%ld dropped=%ld lost.middleware=%ld lost.rejected=%ld "
               "lost.oversize=%ld%s%s\n", n, left, static_cast<long>(reader.overflowed()),
               static_cast<long>(reader.lost()), static_cast<long>(reader.rejected()),
               static_cast<long>(dds::middleware_oversize()), own.empty() ? "" : " ", own.c_str());
  std::fflush(stderr);
  dds::arm_exit_watchdog("magdot echo");
  return n;
}

long echo(const EchoOpts& o) {
  const std::string& t = o.topic;
  if (t == dds::kJointAnglesTopic) {
    AnglesCsvWriter out(o.out);
    // The angles that never came, by their proximal frames' numbers (frames
    // that gave no angle upstream, or angles lost on the way).
    dds::SequenceGaps gaps;
    const long n = take<msg::JointAnglesPubSubType>(o, [&](const msg::JointAngles& a) {
      gaps.feed(a.joint().to_string(), a.session(), a.seq());
      out.row(dds::to_seconds(a.stamp_ns()), a.joint().to_string(), a.dof(), a.theta_deg(), a.phi_deg(), a.sigma_theta_deg(),
              a.sigma_phi_deg(), a.quality(), NAN, NAN);
    }, [&] {
      out.close();
      std::fprintf(stderr, "magdot echo: %llu angles missing by their frames' numbers, %llu sessions\n",
                   gaps.missing(), gaps.sessions());
      return gap_counts(gaps);
    });
    return n;
  }
  if (t == dds::kRawTopic || t == dds::kCalibratedTopic) {
    // A raw recording is in time order (SPEC §4): the units' streams come
    // interleaved as the middleware hands them out, so they are merged first.
    RawRecordingWriter out(o.out);
    constexpr size_t kMaxHeld = 100000;
    pipeline::TimeOrderBuffer order({}, o.reorder_window_s, kMaxHeld, [&](const UnitFrame& f) { out.write(f); });
    const long n = take<msg::UnitFramePubSubType>(o, [&](const msg::UnitFrame& m) {
      UnitFrame f;
      f.unit = m.unit().to_string();
      f.t_s = dds::to_seconds(m.stamp_ns());
      for (const auto& s : m.readings())
        f.readings.push_back({s.sensor(), Eigen::Vector3d(s.bx_uT(), s.by_uT(), s.bz_uT()), s.temp_C(), 0.0, 0});
      order.push(std::move(f));
    }, [&] {
      order.flush();
      out.close();
      return std::string();
    });
    if (order.late() > 0)
      std::fprintf(stderr, "magdot echo: %ld frames came later than --reorder-window: the recording is out of order\n",
                   order.late());
    return n;
  }
  if (t == dds::kMagnetPoseTopic) {
    CsvWriter out(o.out, {"t_s", "observer", "target", "x_mm", "y_mm", "z_mm", "mx", "my", "mz", "moment_Am2",
                          "residual_uT", "iterations"});
    const long n = take<msg::MagnetPosePubSubType>(o, [&](const msg::MagnetPose& p) {
      out.num(dds::to_seconds(p.stamp_ns()), 6).str(p.observer().to_string()).str(p.target().to_string());
      for (double v : p.position_mm()) out.num(v, 4);
      for (double v : p.moment_dir()) out.num(v, 6);
      out.num(p.moment_Am2(), 5).num(p.residual_uT(), 4).integer(p.iterations());
      out.end_row();
    }, [&] {
      out.close();
      return std::string();
    });
    return n;
  }
  if (t == dds::kSkeletonTopic) {
    CsvWriter out(o.out, {"t_s", "body", "segment", "x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz"});
    // One skeleton per frame of the body's first joint: those that never
    // came, by the frames' numbers.
    dds::SequenceGaps gaps;
    const long n = take<msg::SkeletonPubSubType>(o, [&](const msg::Skeleton& s) {
      gaps.feed(s.body().to_string(), s.session(), s.seq());
      for (const auto& seg : s.segments()) {
        out.num(dds::to_seconds(s.stamp_ns()), 6).str(s.body().to_string()).str(seg.segment().to_string());
        for (double v : seg.position_mm()) out.num(v, 3);
        for (double v : seg.orientation_wxyz()) out.num(v, 6);
        out.end_row();
      }
    }, [&] {
      out.close();
      std::fprintf(stderr, "magdot echo: %llu skeletons missing by their frames' numbers, %llu sessions\n",
                   gaps.missing(), gaps.sessions());
      return gap_counts(gaps);
    });
    return n;
  }
  if (t == dds::kStatusTopic) {
    CsvWriter out(o.out, {"service", "rate_hz", "received", "published", "consumed", "dropped", "refused", "lost",
                          "stream_t_s", "sessions", "last_error"});
    const long n = take<msg::StatusPubSubType>(o, [&](const msg::Status& s) {
      out.str(s.service().to_string()).num(s.rate_hz(), 1).integer(long(s.received())).integer(long(s.published()));
      out.integer(long(s.consumed())).integer(long(s.dropped())).integer(long(s.refused())).integer(long(s.lost()));
      out.num(dds::to_seconds(s.stream_stamp_ns()), 6).integer(long(s.sessions()));
      out.str(no_commas(s.last_error().to_string()));
      out.end_row();
    }, [&] {
      out.close();
      return std::string();
    });
    return n;
  }
  if (t == dds::kCalibrationTopic) {
    AtomicFile f(o.out);
    const long n = take<msg::CalibrationDocPubSubType>(o, [&](const msg::CalibrationDoc& d) {
      f.write("# from " + (d.source().empty() ? std::string("(no calibration)") : d.source()) + "\n" + d.yaml());
    }, [&] {
      f.commit();
      return std::string();
    });
    return n;
  }
  fail("", 0, "TOPIC", "unknown topic '" + t + "'");
}

}  // namespace

void add_echo_verb(CLI::App& app) {
  auto o = std::make_shared<EchoOpts>();
  auto* cmd = app.add_subcommand("echo", "Subscribe to MagDot topics and write what arrives as CSV or MCAP");
  cmd->add_option("TOPIC", o->topics, "magdot/raw, magdot/calibrated, magdot/magnet_pose, magdot/joint_angles, "
                                      "magdot/skeleton, magdot/calibration or magdot/status (one for CSV, any for MCAP)")
      ->required()
      ->check(CLI::IsMember({dds::kRawTopic, dds::kCalibratedTopic, dds::kMagnetPoseTopic, dds::kJointAnglesTopic,
                             dds::kSkeletonTopic, dds::kCalibrationTopic, dds::kStatusTopic}));
  cmd->add_option("--out", o->out, "File to write (default -: standard output; MCAP needs a file)");
  cmd->add_option("--format", o->format, "csv (default) or mcap (docs/formats.md)")
      ->check(CLI::IsMember({"csv", "mcap"}));
  cmd->add_option("--rig", o->rig, "MCAP with magdot/skeleton: also /joint_states, /tf, /tf_static and "
                                   "/robot_description, from this rig's body (docs/ros2.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--count", o->count, "Stop after this many samples (default 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  // Spans of time: up to the day any span of MagDot may take (limits.h).
  const CLI::Range span(0.0, limits::kMaxDuration_s);
  cmd->add_option("--idle", o->idle_s, "Stop when no sample came for this many seconds, after the first")->check(span);
  cmd->add_option("--timeout", o->timeout_s, "Stop after this many seconds in all (default 0: no limit)")
      ->check(span);
  cmd->add_option("--reorder-window", o->reorder_window_s,
                  "magdot/raw and magdot/calibrated: seconds of frame time a frame may come behind later ones and "
                  "still be written in time order (default 5)")
      ->check(span);
  dds::add_domain_option(*cmd, o->domain);
  dds::add_security_option(*cmd);
  cmd->callback([o] {
    for (size_t i = 0; i < o->topics.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (o->topics[i] == o->topics[j]) fail("", 0, "TOPIC", "'" + o->topics[i] + "' given twice");
    if (o->format == "csv") {
      if (o->topics.size() != 1) fail("", 0, "TOPIC", "CSV takes one topic (MCAP takes several: --format mcap)");
      if (!o->rig.empty()) fail("", 0, "--rig", "taken by --format mcap only");
      o->topic = o->topics.front();
    }
    dds::install_signal_handlers();
    dds::enable_exit_watchdog();
    if (o->format == "mcap")
      echo_mcap(*o);
    else
      echo(*o);
  });
}

}  // namespace magdot::cli
