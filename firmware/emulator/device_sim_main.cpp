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
  std::string rig, scenario, unit, out;
  bool pty = false;
  double speed = 1.0, drift_ppm = 0.0, offset_ms = 0.0, corrupt = 0.0;
  std::vector<std::string> faults;
  unsigned seed = 1;
};

// The stream's end: a pty (made here, its path printed) or a file.
class Output {
 public:
  explicit Output(const Options& o) {
    if (o.pty) {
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
    } else if (o.out == "-") {
      fd_ = STDOUT_FILENO;
      path_ = "stdout";
    } else {
      fd_ = ::open(o.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0) fail(o.out, 0, "--out", std::string("cannot write: ") + std::strerror(errno));
      path_ = o.out;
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
  void drain(std::chrono::milliseconds deadline) const {
    if (!pty_) return;
    const int s = ::open(path_.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (s < 0) return;
    const auto end = std::chrono::steady_clock::now() + deadline;
    int queued = 1;
    while (!g_stop && std::chrono::steady_clock::now() < end && ::ioctl(s, FIONREAD, &queued) == 0 && queued > 0 &&
           !reader_gone())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::close(s);
  }

 private:
  int fd_ = -1;
  bool pty_ = false;
  std::string path_;
};

class FrameForwarder : public sim::SimulationSink {
 public:
  FrameForwarder(const Options& o, const Unit& unit, EmulatedUnit& emu, Output& out)
      : o_(o), unit_(unit), emu_(emu), out_(out), rng_(o.seed), coin_(o.corrupt), bit_(0, 7) {}
  void frame(const UnitFrame& f) override {
    if (g_stop || ended_) throw Ended{};
    if (f.unit != unit_.id) return;
    std::vector<uint8_t> bytes = emu_.sample(f);
    if (o_.corrupt > 0)
      for (auto& b : bytes)
        if (coin_(rng_)) b ^= static_cast<uint8_t>(1u << bit_(rng_)), ++corrupted_;
    if (o_.speed > 0) {
      if (!t0_) t0_ = f.t_s, start_ = std::chrono::steady_clock::now();
      std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>((f.t_s - *t0_) / o_.speed)));
    }
    if (!out_.write_all(bytes.data(), bytes.size())) {
      ended_ = true;
      throw Ended{};
    }
    ++frames_, bytes_ += bytes.size();
  }
  struct Ended {};
  long frames_ = 0, bytes_ = 0, corrupted_ = 0;
  bool ended_ = false;

 private:
  const Options& o_;
  const Unit& unit_;
  EmulatedUnit& emu_;
  Output& out_;
  std::optional<double> t0_;
  std::chrono::steady_clock::time_point start_;
  std::mt19937 rng_;
  std::bernoulli_distribution coin_;
  std::uniform_int_distribution<int> bit_;
};

int run(const Options& o) {
  const Rig rig = load_rig(o.rig);
  const sim::Scenario sc = sim::load_scenario(o.scenario, rig);
  const Unit* unit = rig.find_unit(o.unit);
  if (!unit) fail(o.rig, 0, "--unit", "no unit '" + o.unit + "' in the rig");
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
  for (const auto& f : o.faults) faults.push_back(parse_fault(f));
  EmulatedUnit emu(cfg, UnitClock{o.offset_ms * 1e-3, o.drift_ppm}, faults);
  if (!emu.power_on()) fail("", 0, "--unit", "a sensor did not take its settings at power-on");

  Output out(o);
  std::fprintf(stdout, "magdot-device-sim: unit %s (hardware id %ld) on %s, %d Hz, OSR %d, DIG_FILT %d, %u us per frame\n",
               unit->id.c_str(), unit->hardware_id, out.path().c_str(), cfg.rate_hz, cfg.settings.osr,
               cfg.settings.dig_filt, frame_time_us(cfg.settings, cfg.sensors));
  std::fflush(stdout);
  if (out.pty() && !out.wait_for_reader()) return 0;
  // A delimiter first: the receiver starts with a clean frame boundary.
  const uint8_t delimiter = protocol::kDelimiter;
  out.write_all(&delimiter, 1);
  FrameForwarder fwd(o, *unit, emu, out);
  sim::Simulator simulator(rig, sc);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    simulator.run_session(fwd);
  } catch (const FrameForwarder::Ended&) {
  }
  if (!fwd.ended_ && !g_stop) out.drain(std::chrono::seconds(10));
  std::fprintf(stderr,
               "magdot-device-sim: %s: sent=%ld bytes=%ld corrupted_bytes=%ld reinitialisations=%u seconds=%.1f%s\n",
               unit->id.c_str(), fwd.frames_, fwd.bytes_, fwd.corrupted_, emu.sampler().reinitialisations(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
               fwd.ended_ ? " (the reader closed the line)" : g_stop ? " (stopped by a signal)" : "");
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
  app.add_option("--unit", o.unit, "The rig's unit this device is")->required();
  auto* pty = app.add_flag("--pty", o.pty, "Stream to a new pseudo-terminal (its path is printed), once a reader opens it");
  app.add_option("--out", o.out, "Stream to this file instead ('-': stdout)")->excludes(pty);
  app.add_option("--speed", o.speed, "Pace: 1 the unit's own rate, 10 ten times as fast, 0 as fast as written (default 1)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--drift-ppm", o.drift_ppm, "The unit's clock runs this much fast (default 0)")->check(CLI::Range(-1e4, 1e4));
  app.add_option("--clock-offset-ms", o.offset_ms, "The unit's clock at the session's start (default 0)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_option("--corrupt", o.corrupt, "Probability of flipping one bit of each byte on the line (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--fault", o.faults,
                 "Inject a sensor fault: no-answer:SENSOR@SECONDS, reset:SENSOR@SECONDS or flip:SENSOR@SECONDS "
                 "(repeatable)");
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
