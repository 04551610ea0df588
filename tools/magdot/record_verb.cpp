// magdot record --serial DEVICE ... --rig RIG --out session.csv: a raw
// recording (SPEC §4) straight from units on serial lines, through the
// decoder, checks, conversion and clock alignment acquisition's --serial
// uses, with a progress line; the file appears whole when the recording
// ends (the lines close, --duration passes, or a signal).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "acquisition/serial/serial_source.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/recording.h"
#include "common/rig.h"
#include "dds/node.h"
#include "dds/status.h"
#include "verbs.h"

namespace magdot::cli {

namespace {

struct RecordOptions {
  std::string rig, out;
  std::vector<std::string> serial;
  long baud = acquisition::serial::kUnitBaud;
  double duration_s = 0;
};

// Frames of several units come in arrival order; SPEC §4 wants time order.
// They wait this long (of frame time) to be put in it.
constexpr double kReorder_s = 0.5;

void record(const RecordOptions& o) {
  const Rig rig = load_rig(o.rig);
  acquisition::serial::SerialSource source(rig, o.serial, o.baud);
  RawRecordingWriter out(o.out);
  std::multimap<double, UnitFrame> waiting;
  dds::Counters c;
  double newest = -1e300;
  auto flush = [&](double before) {
    while (!waiting.empty() && waiting.begin()->first < before) {
      out.write(waiting.begin()->second);
      ++c.published;
      waiting.erase(waiting.begin());
    }
  };
  const bool tty = ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto last_line = start;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto progress = [&](bool final) {
    const auto l = source.link();
    std::fprintf(stderr, "%smagdot record: %.0f s, %llu frames written, %llu lost, %llu refused, %llu CRC errors%s",
                 tty ? "\r" : "", elapsed(), c.published, source.missing(), c.refused(), l.crc_errors,
                 tty && !final ? "" : "\n");
  };
  source.run(
      [&](const UnitFrame& f) {
        ++c.received;
        newest = std::max(newest, f.t_s);
        waiting.emplace(f.t_s, f);
        flush(newest - kReorder_s);
      },
      [&](const std::string& reason, const std::string& message) {
        ++c.received;
        c.refuse("magdot record", reason, message);
      },
      [&] { return dds::stop_requested() || (o.duration_s > 0 && elapsed() >= o.duration_s); },
      [&] {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_line >= std::chrono::seconds(tty ? 1 : 10)) progress(false), last_line = now;
      });
  flush(1e300);
  progress(true);
  // Nothing came: no file, rather than one that says a session was empty.
  if (c.published == 0) fail(o.out, 0, "--serial", "no frame came from the units: nothing recorded");
  out.close();
  const auto l = source.link();
  c.lost_before["link"] = source.missing();
  c.link = {{"crc_errors", l.crc_errors}, {"malformed", l.malformed}, {"resyncs", l.resyncs},
            {"bytes_skipped", l.bytes_skipped}};
  std::fprintf(stderr, "%s\n", dds::format_counters("record", c).c_str());
}

}  // namespace

void add_record_verb(CLI::App& app) {
  auto o = std::make_shared<RecordOptions>();
  auto* cmd = app.add_subcommand("record", "Record a raw session (SPEC §4) straight from units on serial lines");
  cmd->add_option("--rig", o->rig, "Rig YAML file (units by hardware_id)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--serial", o->serial, "A unit's serial line (a tty, or the pty magdot-device-sim prints); repeat it")
      ->required();
  cmd->add_option("--baud", o->baud, "Baud rate of the lines (default 1000000, the unit's)");
  cmd->add_option("--out", o->out, "Raw recording to write (it appears whole at the end)")->required();
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (default: when the lines close, or Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    dds::install_signal_handlers();
    record(*o);
  });
}

}  // namespace magdot::cli
