// magdot-device-sim: one MagDot unit, emulated. The firmware's core runs
// against a register-level model of its ten MLX90393 chips whose fields come
// from the project's simulator (a rig, a scenario, one of its units), and
// the framed byte stream (firmware/PROTOCOL.md) goes to a pseudo-terminal,
// whose path it prints, or to a file or stdout, at the unit's own clock.
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <thread>

#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "common/build_info.h"
#include "common/error.h"
#include "common/rig.h"
#include "emulator/emulated_unit.h"

namespace magdot::firmware::emulator {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Options {
  std::string rig, scenario, out;
  std::vector<std::string> units;
  bool pty = false;
  double speed = 1.0, corrupt = 0.0;
  std::vector<double> drift_ppm, offset_ms;  // per unit, in order
  std::vector<std::string> faults;
  unsigned seed = 1;
};

// The stream's end: a pty (made here, its path printed) or a file.
class Output {
 public:
  Output(bool pty, const std::string& file) {
    if (pty) {
      fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
      if (fd_ < 0 || ::grantpt(fd_) != 0 || ::unlockpt(fd_) != 0) fail("", 0, "--pty", std::strerror(errno));
      path_ = ::ptsname(fd_);
      // Raw from the start (the settings stay with the pty), and opened and
      // closed once: from then on the master polls POLLHUP until a reader
      // opens the other end.
      const int s = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
      termios t{};
      if (s < 0 || ::tcgetattr(s, &t) != 0) fail(path_, 0, "--pty", std::strerror(errno));
      ::cfmakeraw(&t);
      ::tcsetattr(s, TCSANOW, &t);
      ::close(s);
      pty_ = true;
    } else if (file == "-") {
      fd_ = STDOUT_FILENO;
      path_ = "stdout";
    } else {
      fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0) fail(file, 0, "--out", std::string("cannot write: ") + std::strerror(errno));
      path_ = file;
    }
  }
  ~Output() {
    if (fd_ > STDOUT_FILENO) ::close(fd_);
  }
  const std::string& path() const { return path_; }
  bool pty() const { return pty_; }
  bool reader_gone() const {
    pollfd p{fd_, POLLOUT, 0};
    return pty_ && ::poll(&p, 1, 0) > 0 && (p.revents & POLLHUP);
  }
  // Waits for the reader to open the pty; false on a signal.
  bool wait_for_reader() const {
    while (!g_stop) {
      if (!reader_gone()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  // All of it, or false when the reader has gone.
  bool write_all(const uint8_t* p, size_t n) {
    while (n > 0 && !g_stop) {
      const ssize_t w = ::write(fd_, p, n);
      if (w > 0) {
        p += w, n -= static_cast<size_t>(w);
      } else if (w < 0 && errno == EINTR) {
        continue;
      } else {
        return false;
      }
    }
    return n == 0;
  }
  // At the end: until the reader has taken every byte (at most `deadline`).
  // Closing hangs the pty up, which discards what its reader has not read.
  // Bytes written pass through the kernel's flip buffer before the reader's
  // queue shows them, so the queue must stay empty for a while.
  void drain(std::chrono::milliseconds deadline) const {
    if (!pty_) return;
    const int s = ::open(path_.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (s < 0) return;
    const auto end = std::chrono::steady_clock::now() + deadline;
    int empty_checks = 0, queued = 0;
    while (!g_stop && empty_checks < 5 && std::chrono::steady_clock::now() < end && !reader_gone() &&
           ::ioctl(s, FIONREAD, &queued) == 0) {
      empty_checks = queued == 0 ? empty_checks + 1 : 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::close(s);
  }
 private:
  int fd_ = -1;
  bool pty_ = false;
  std::string path_;
};

// One emulated unit and its line.
struct Device {
  const Unit* unit;
  std::unique_ptr<EmulatedUnit> emu;
  std::unique_ptr<Output> out;
  std::mt19937 rng;
  long frames = 0, bytes = 0, corrupted = 0, hit = 0;  // hit: frames with a corrupted byte
  bool ended = false;
};

// The simulator's frames to their units, paced at one clock for all: the
// units live in one world, so one instant reaches every line together.
class FrameForwarder : public sim::SimulationSink {
 public:
  FrameForwarder(const Options& o, std::vector<Device>& devices) : o_(o), devices_(devices), coin_(o.corrupt), bit_(0, 7) {}
  void frame(const UnitFrame& f) override {
    if (g_stop) throw Ended{};
    Device* d = nullptr;
    for (auto& x : devices_)
      if (x.unit->id == f.unit) d = &x;
    if (!d || d->ended) return;
    std::vector<uint8_t> bytes = d->emu->sample(f);
    if (o_.corrupt > 0) {
      const long before = d->corrupted;
      for (auto& b : bytes)
        if (coin_(d->rng)) b ^= static_cast<uint8_t>(1u << bit_(d->rng)), ++d->corrupted;
      d->hit += d->corrupted > before;
    }
    if (o_.speed > 0) {
      if (!t0_) t0_ = f.t_s, start_ = std::chrono::steady_clock::now();
      std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>((f.t_s - *t0_) / o_.speed)));
    }
    if (!d->out->write_all(bytes.data(), bytes.size())) {
      d->ended = true;
      for (const auto& x : devices_)
        if (!x.ended) return;
      throw Ended{};
    }
    ++d->frames, d->bytes += static_cast<long>(bytes.size());
  }
  struct Ended {};

 private:
  const Options& o_;
  std::vector<Device>& devices_;
  std::optional<double> t0_;
  std::chrono::steady_clock::time_point start_;
  std::bernoulli_distribution coin_;
  std::uniform_int_distribution<int> bit_;
};

int run(const Options& o) {
  const Rig rig = load_rig(o.rig);
  const sim::Scenario sc = sim::load_scenario(o.scenario, rig);
  if (o.units.size() > 1 && !o.pty) fail("", 0, "--out", "one unit per file: stream several units with --pty");
  if (o.drift_ppm.size() > o.units.size() || o.offset_ms.size() > o.units.size())
    fail("", 0, "--drift-ppm", "more values than units (one per --unit, in order)");
  std::vector<Device> devices;
  for (size_t i = 0; i < o.units.size(); ++i) {
    const Unit* unit = rig.find_unit(o.units[i]);
    if (!unit) fail(o.rig, 0, "--unit", "no unit '" + o.units[i] + "' in the rig");
    for (const auto& d : devices)
      if (d.unit == unit) fail("", 0, "--unit", "unit '" + unit->id + "' given twice");
    if (unit->sensors_mm.size() > protocol::kMaxSensors)
      fail(o.rig, 0, "--unit", unit->id + " has more sensors than a frame carries");
    SamplerConfig cfg;
    cfg.unit_id = static_cast<uint16_t>(unit->hardware_id);
    cfg.sensors = static_cast<int>(unit->sensors_mm.size());
    cfg.rate_hz = static_cast<uint16_t>(std::lround(sc.rate_hz));
    bool fits = false;
    cfg.settings = settings_for_rate(cfg.rate_hz, cfg.sensors, fits);
    if (!fits || std::abs(sc.rate_hz - cfg.rate_hz) > 1e-9)
      fail(o.scenario, 0, "rate_hz", "a unit samples at a whole rate whose frame time fits its period; " +
                                         std::to_string(sc.rate_hz) + " Hz does not");
    std::vector<Fault> faults;
    for (const auto& text : o.faults) {
      const auto slash = text.find('/');
      if (slash != std::string::npos && text.substr(0, slash) != unit->id) continue;
      faults.push_back(parse_fault(slash == std::string::npos ? text : text.substr(slash + 1)));
    }
    const UnitClock clock{i < o.offset_ms.size() ? o.offset_ms[i] * 1e-3 : 0.0,
                          i < o.drift_ppm.size() ? o.drift_ppm[i] : 0.0};
    Device d{unit, std::make_unique<EmulatedUnit>(cfg, clock, faults), std::make_unique<Output>(o.pty, o.out),
             std::mt19937(o.seed + static_cast<unsigned>(i))};
    if (!d.emu->power_on()) fail("", 0, "--unit", unit->id + ": a sensor did not take its settings at power-on");
    std::fprintf(stdout, "magdot-device-sim: unit %s (hardware id %ld) on %s, %d Hz, OSR %d, DIG_FILT %d, %u us per frame\n",
                 unit->id.c_str(), unit->hardware_id, d.out->path().c_str(), cfg.rate_hz, cfg.settings.osr,
                 cfg.settings.dig_filt, frame_time_us(cfg.settings, cfg.sensors));
    devices.push_back(std::move(d));
  }
  std::fflush(stdout);
  for (auto& d : devices)
    if (d.out->pty() && !d.out->wait_for_reader()) return 0;
  // A delimiter first: each receiver starts at a clean frame boundary.
  const uint8_t delimiter = protocol::kDelimiter;
  for (auto& d : devices) d.out->write_all(&delimiter, 1);
  FrameForwarder fwd(o, devices);
  sim::Simulator simulator(rig, sc);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    simulator.run_session(fwd);
  } catch (const FrameForwarder::Ended&) {
  }
  for (auto& d : devices)
    if (!d.ended && !g_stop) d.out->drain(std::chrono::seconds(10));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& d : devices)
    std::fprintf(stderr,
                 "magdot-device-sim: %s: sent=%ld bytes=%ld corrupted_bytes=%ld corrupted_frames=%ld "
                 "reinitialisations=%u seconds=%.1f%s\n",
                 d.unit->id.c_str(), d.frames, d.bytes, d.corrupted, d.hit, d.emu->sampler().reinitialisations(),
                 seconds, d.ended ? " (the reader closed the line)" : g_stop ? " (stopped by a signal)" : "");
  return 0;
}

}  // namespace

}  // namespace magdot::firmware::emulator

int main(int argc, char** argv) {
  using namespace magdot::firmware::emulator;
  CLI::App app{"MagDot unit emulator: the firmware's core over a register-level model of the unit's MLX90393 chips, "
               "fed by the simulator; writes the unit's framed stream (firmware/PROTOCOL.md)",
               "magdot-device-sim"};
  app.set_version_flag("--version", std::string("magdot-device-sim ") + magdot::build_info::kVersion);
  Options o;
  app.add_option("--rig", o.rig, "Rig YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--scenario", o.scenario, "Scenario to simulate (config/scenarios/)")->required()->check(CLI::ExistingFile);
  app.add_option("--unit", o.units, "A unit of the rig to be (repeatable: units of one world, paced together)")
      ->required();
  auto* pty = app.add_flag("--pty", o.pty,
                           "Stream each unit to a new pseudo-terminal (its path is printed), once readers have opened "
                           "them all");
  app.add_option("--out", o.out, "Stream the one unit to this file instead ('-': stdout)")->excludes(pty);
  app.add_option("--speed", o.speed, "Pace: 1 the unit's own rate, 10 ten times as fast, 0 as fast as written (default 1)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--drift-ppm", o.drift_ppm, "How much fast each unit's clock runs, one per --unit in order (default 0)")
      ->check(CLI::Range(-1e4, 1e4));
  app.add_option("--clock-offset-ms", o.offset_ms, "Each unit's clock at the session's start, one per --unit (default 0)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_option("--corrupt", o.corrupt, "Probability of flipping one bit of each byte on the line (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--fault", o.faults,
                 "Inject a sensor fault: [UNIT/]KIND:SENSOR@SECONDS, KIND no-answer, reset or flip (a register "
                 "bit); without UNIT, in every unit (repeatable)");
  app.add_option("--seed", o.seed, "Seed of the line corruption (default 1)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!o.pty && o.out.empty()) {
    std::fprintf(stderr, "magdot-device-sim: --pty or --out: give where the stream goes\n");
    return 2;
  }
  // Without SA_RESTART: a write blocked on a reader that does not read
  // returns on the signal.
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return run(o);
  } catch (const magdot::Error& e) {
    std::fprintf(stderr, "magdot-device-sim: %s\n", e.what());
    return 1;
  }
}
