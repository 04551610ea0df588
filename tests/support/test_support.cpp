#include "support/test_support.h"

#include "common/error.h"
#include "common/results_csv.h"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace magdot::test {

namespace fs = std::filesystem;

std::string scratch_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("magdot_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  static bool registered = false;
  if (!registered) {
    registered = true;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("magdot_test_" + std::to_string(::getpid())), ec);
    });
  }
  return p.string();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream ss(read_file(path));
  std::string line;
  std::getline(ss, line);
  while (std::getline(ss, line)) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

std::string source_path(const std::string& relative) {
  return std::string(MAGDOT_SOURCE_DIR) + "/" + relative;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

namespace {
// A process stuck past its deadline: its threads' stacks go to its `err`
// before it is killed, when gdb is installed, so a rare hang leaves its
// cause in the test's output.
void dump_stacks(pid_t pid, const std::string& err_path) {
  if (::access("/usr/bin/gdb", X_OK) != 0) return;
  const std::string cmd = "{ echo '(stacks of the stuck process)'; timeout 60 /usr/bin/gdb -batch -nx -p " +
                          std::to_string(pid) + " -ex 'thread apply all bt' 2>&1; } >> '" + err_path + "'";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "(stacks of process %d not taken)\n", pid);
}
}  // namespace

Process::Process(const std::string& program, const std::vector<std::string>& args) {
  const std::string dir = scratch_dir("run_" + std::to_string(std::rand()));
  out_path_ = dir + "/out";
  err_path_ = dir + "/err";
  std::string bin = program.find('/') == std::string::npos
                        ? std::filesystem::path(MAGDOT_BIN).parent_path().string() + "/" + program
                        : program;
  // The child's freopen would flush a copy of what this process has not
  // written yet: flushed here, it is written once.
  std::fflush(stdout);
  std::fflush(stderr);
  pid_ = ::fork();
  if (pid_ == 0) {
    // A process group of its own: a deadline kills it with all it started.
    ::setpgid(0, 0);
    std::vector<char*> argv;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!std::freopen(out_path_.c_str(), "w", stdout) || !std::freopen(err_path_.c_str(), "w", stderr))
      ::_exit(126);
    // Nothing of this process but its standard streams: Fast DDS's sockets
    // are not close-on-exec, and a service holding them keeps a test's
    // ports bound (and its receive queues shared) while it lives.
    ::close_range(3, ~0u, 0);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
}

Process::~Process() {
  if (!done_) finish(true);
}

RunResult Process::finish(bool terminate, int deadline_s) {
  if (done_) return result_;
  if (terminate) {
    ::kill(pid_, SIGTERM);
    ::kill(pid_, SIGCONT);  // a stopped process takes the signal only once it runs
  }
  int status = 0;
  struct rusage usage {};
  // Every wait has a deadline: past it the process is killed, and its
  // result says so (exit code 128 + SIGKILL, and a line in `err`).
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(deadline_s);
  bool killed = false;
  while (::wait4(pid_, &status, WNOHANG, &usage) == 0) {
    if (!killed && std::chrono::steady_clock::now() > end) {
      dump_stacks(pid_, err_path_);
      ::kill(-pid_, SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result_.peak_rss_kb = usage.ru_maxrss;
  result_.out = read_file(out_path_);
  result_.err = read_file(err_path_);
  if (killed) result_.err += "\n(killed: still running " + std::to_string(deadline_s) + " s after the wait began)\n";
  done_ = true;
  return result_;
}

bool Process::wait_for_output(const std::string& text, int deadline_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(deadline_s);
  while (std::chrono::steady_clock::now() < end) {
    if (read_file(out_path_).find(text) != std::string::npos) return true;
    if (ended()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

bool Process::ended() {
  siginfo_t info{};
  // Asked without reaping it: finish() collects the result.
  return done_ || (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_);
}

std::string Process::output() const { return read_file(out_path_); }

void Process::signal(int sig) {
  if (!done_) ::kill(pid_, sig);
}

bool Process::pause(int deadline_s) {
  if (done_) return false;
  ::kill(pid_, SIGSTOP);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(deadline_s);
  const std::string tasks = "/proc/" + std::to_string(pid_) + "/task";
  while (std::chrono::steady_clock::now() < end) {
    bool all = true;
    std::error_code ec;
    for (const auto& t : std::filesystem::directory_iterator(tasks, ec)) {
      // The state follows the command name in parentheses: ") T ".
      const std::string stat = read_file(t.path().string() + "/stat");
      const size_t close = stat.rfind(')');
      all &= close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'T';
    }
    if (!ec && all) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

RunResult run_magdot(const std::vector<std::string>& args) { return Process(MAGDOT_BIN, args).finish(); }

long count_in(const std::string& text, const std::string& service, const std::string& key) {
  const auto at = text.rfind(service + ": received=");
  if (at == std::string::npos) return -1;
  const auto line = " " + text.substr(at, text.find('\n', at) - at);
  const auto w = line.find(" " + key + "=");
  if (w == std::string::npos) return 0;
  return std::stol(line.substr(w + key.size() + 2));
}

CalibratedSession simulate_and_calibrate(const std::string& name, const std::string& rig_relative,
                                         const std::string& scenario_yaml) {
  CalibratedSession x;
  x.dir = scratch_dir(name);
  x.rig = source_path(rig_relative);
  x.scenario = x.dir + "/s.yaml";
  write_file(x.scenario, scenario_yaml);
  x.session = x.dir + "/session.csv";
  x.truth = x.dir + "/truth.csv";
  x.cal = x.dir + "/cal.yaml";
  x.replay = x.dir + "/replay.csv";
  auto run = [](const std::vector<std::string>& args) {
    const RunResult r = run_magdot(args);
    if (r.exit_code != 0) throw std::runtime_error("magdot " + args[0] + " failed: " + r.err);
  };
  run({"simulate", "--rig", x.rig, "--scenario", x.scenario, "--out", x.dir});
  run({"calibrate", "thermal", "--rig", x.rig, "--input", x.dir + "/thermal.csv", "--out", x.cal});
  run({"calibrate", "iron", "--rig", x.rig, "--input", x.dir + "/iron.csv", "--cal", x.cal, "--out", x.cal});
  run({"calibrate", "bias", "--rig", x.rig, "--input", x.dir + "/bias.csv", "--cal", x.cal, "--out", x.cal});
  run({"replay", "--rig", x.rig, "--cal", x.cal, "--input", x.session, "--out", x.replay});
  return x;
}

CalibratedSession elbow_sweep(const std::string& name, int seed, double period_s, int cycles) {
  std::ostringstream y;
  y << "seed: " << seed << "\nrate_hz: 50\nmotions: {elbow: [{sweep: {from_deg: 0, to_deg: 120, period_s: " << period_s
    << ", cycles: " << cycles << "}}]}\ncalibration: {bias_s: 5, thermal_s: 120, iron_s: 60}\n";
  return simulate_and_calibrate(name, "config/rigs/elbow.yaml", y.str());
}

DemoRun live_body_demo(const std::string& name, int domain, const std::vector<std::pair<std::string, std::string>>& env) {
  const std::string out = scratch_dir(name);
  const EnvForScope d("MAGDOT_DOMAIN", std::to_string(domain)), o("MAGDOT_OUT", out);
  std::vector<std::unique_ptr<EnvForScope>> set;
  for (const auto& [k, v] : env) set.push_back(std::make_unique<EnvForScope>(k, v));
  return {Process("/bin/bash", {source_path("scripts/live_demo.sh"), build_dir()}).finish(false, 300),
          out + "/live_body_demo"};
}

namespace {

void put_env(const std::string& name, const std::optional<std::string>& value) {
  if (value)
    ::setenv(name.c_str(), value->c_str(), 1);
  else
    ::unsetenv(name.c_str());
}

}  // namespace

EnvForScope::EnvForScope(std::string name, const std::optional<std::string>& value) : name_(std::move(name)) {
  if (const char* v = std::getenv(name_.c_str())) before_ = v;
  put_env(name_, value);
}

EnvForScope::~EnvForScope() { put_env(name_, before_); }

std::set<std::string> shared_memory_entries() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec))
    if (e.path().filename().string().find("fastrtps_") != std::string::npos) out.insert(e.path().filename());
  return out;
}

std::set<std::string> SharedMemoryLeftovers::since() const {
  std::set<std::string> out;
  for (const auto& e : shared_memory_entries())
    if (!before_.count(e)) out.insert(e);
  return out;
}

SharedMemoryLeftovers::~SharedMemoryLeftovers() {
  std::error_code ec;
  for (const auto& e : since()) fs::remove("/dev/shm/" + e, ec);
}

RunResult sh(const std::string& command, int deadline_s) {
  return Process("/bin/sh", {"-c", command}).finish(false, deadline_s);
}

std::string build_dir() { return fs::path(MAGDOT_BIN).parent_path().parent_path().string(); }

std::string make_security_domain(const std::string& dir) {
  auto run = [](const std::vector<std::string>& args) {
    const RunResult r = run_magdot(args);
    if (r.exit_code != 0) throw std::runtime_error("magdot " + args[0] + " " + args[1] + " failed: " + r.err);
  };
  run({"security", "init", dir});
  const std::vector<std::vector<std::string>> identities = {
      {"acquisition", "magdot/raw,magdot/status", "magdot/stream_position"},
      {"calibration", "magdot/calibrated,magdot/calibration,magdot/status,magdot/stream_position", "magdot/raw"},
      {"tracking", "magdot/joint_angles,magdot/magnet_pose,magdot/status", "magdot/calibrated,magdot/calibration"},
      {"body_model", "magdot/skeleton,magdot/status", "magdot/joint_angles"},
      {"recorder", "", "magdot/joint_angles,magdot/skeleton"},
      {"health", "", "magdot/status"},
      {"snoop", "", "magdot/status"}};
  for (const auto& id : identities) {
    std::vector<std::string> args{"security", "add", dir, id[0], "--subscribe", id[2]};
    if (!id[1].empty()) args.insert(args.end(), {"--publish", id[1]});
    run(args);
  }
  return dir;
}

AngleMatch compare_angles(const std::string& a_csv, const std::string& b_csv) {
  // Rows by (time, joint): a recorder writes the joints of one frame time in
  // the order they arrived.
  std::map<std::pair<long long, std::string>, AngleRow> b;
  for (const auto& r : read_angles(b_csv)) b.insert_or_assign({std::llround(r.t_s * 1e6), r.joint}, r);
  AngleMatch m;
  size_t rows = 0;
  for (const auto& r : read_angles(a_csv)) {
    ++rows;
    const auto it = b.find({std::llround(r.t_s * 1e6), r.joint});
    if (it == b.end()) {
      if (m.mismatch.empty())
        m.mismatch = "row " + std::to_string(rows) + ": " + r.joint + " at " + std::to_string(r.t_s) + " s, not in " +
                     b_csv;
      continue;
    }
    ++m.rows;
    const double d = std::abs(r.theta_deg - it->second.theta_deg);
    m.worst_theta_deg = std::max(m.worst_theta_deg, d);
    if (it->second.sigma_theta_deg && *it->second.sigma_theta_deg > 0)
      m.worst_theta_in_sigma = std::max(m.worst_theta_in_sigma, d / *it->second.sigma_theta_deg);
  }
  if (m.mismatch.empty() && rows != b.size())
    m.mismatch = std::to_string(rows) + " rows against " + std::to_string(b.size());
  return m;
}

}  // namespace magdot::test
