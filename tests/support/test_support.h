#pragma once
// Small helpers shared by the tests: scratch files and running the magdot CLI.
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace magdot::test {

// A fresh directory under the build tree, removed at exit of the process.
std::string scratch_dir(const std::string& name);
void write_file(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);
// A CSV file's data rows (after its header), each split at its commas.
std::vector<std::vector<std::string>> csv_rows(const std::string& path);
std::string source_path(const std::string& relative);

// The message of the magdot::Error that `f` throws, or "(no error)".
std::string error_of(const std::function<void()>& f);

struct RunResult {
  int exit_code = -1;
  std::string out;        // stdout
  std::string err;        // stderr
  long peak_rss_kb = 0;   // of the child, from getrusage
};
// Runs build/bin/magdot with the given arguments.
RunResult run_magdot(const std::vector<std::string>& args);

// A count from a service's last line, "<service>: received=N published=N
// … lost.gap=N … unaccounted=N": -1 when there is no such line, 0 for a key
// the line leaves out (it names only the reasons that counted something).
long count_in(const std::string& text, const std::string& service, const std::string& key);

// Whether this build runs under AddressSanitizer (scripts/sanitize.sh).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

// Cyclone DDS on this host only (CYCLONEDDS_URI): loopback, its peers
// found by unicast, as tests/support/fastdds_loopback.xml keeps Fast DDS.
inline constexpr const char* kCycloneLoopback =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery></Domain></CycloneDDS>";

// A session simulated by `magdot simulate` in a scratch directory and
// calibrated like the main job (thermal, iron, bias), with its replay.
struct CalibratedSession {
  std::string dir, rig, scenario, session, truth, cal, replay;
};
CalibratedSession simulate_and_calibrate(const std::string& name, const std::string& rig_relative,
                                         const std::string& scenario_yaml);
// The elbow of config/rigs/elbow.yaml swept 0-120° at 50 Hz, `cycles` times
// over `period_s`, with the calibration recordings the main job uses.
CalibratedSession elbow_sweep(const std::string& name, int seed, double period_s, int cycles);

// A program of build/bin (a service, the tool) running in the background,
// its output going to files; for tests that start real processes.
class Process {
 public:
  Process(const std::string& program, const std::vector<std::string>& args);
  ~Process();  // terminates it if still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  // Waits for it to end (SIGTERM first when `terminate`), at most
  // `deadline_s` seconds before it is killed; returns the result.
  RunResult finish(bool terminate = false, int deadline_s = 600);
  // Waits until its standard output holds `text` (true), it ends, or
  // `deadline_s` pass (false).
  bool wait_for_output(const std::string& text, int deadline_s);
  // Its standard output so far.
  std::string output() const;
  // Whether it has ended (without collecting its result: finish() does).
  bool ended();
  // Sends `sig` to it while it runs.
  void signal(int sig);
  // SIGSTOP, and waits until every thread of it has stopped (a thread
  // running at the signal may still send a packet): false if that did not
  // happen within `deadline_s`.
  bool pause(int deadline_s = 10);
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  std::string out_path_, err_path_;
  bool done_ = false;
  RunResult result_;
};

// The live body demo (scripts/live_demo.sh) of this build into a scratch
// directory `name`, on DDS domain `domain`, with the environment `env`
// (MAGDOT_SPEED, MAGDOT_MCAP, …: docs in the script) for its run only.
struct DemoRun {
  RunResult run;
  std::string dir;  // …/live_body_demo: the recorders' files, session.csv, cal.yaml
};
DemoRun live_body_demo(const std::string& name, int domain, const std::vector<std::pair<std::string, std::string>>& env);

// An environment variable set (or, with nullopt, unset) for a scope: this
// process's participants and the programs it starts see it; its value
// before comes back at the end of the scope, an early return or a failed
// assertion included.
class EnvForScope {
 public:
  EnvForScope(std::string name, const std::optional<std::string>& value);
  ~EnvForScope();
  EnvForScope(const EnvForScope&) = delete;
  EnvForScope& operator=(const EnvForScope&) = delete;

 private:
  std::string name_;
  std::optional<std::string> before_;
};

// What Fast DDS's shared memory holds in /dev/shm (its segments, their
// locks and mutexes), by name.
std::set<std::string> shared_memory_entries();

// For a test that kills participants: a killed process's segments stay in
// /dev/shm (Fast DDS removes them at a clean end only), and a writer that
// wrote to one makes it anew, for no one. At the end of the scope, once
// the test's processes are gone, what came into /dev/shm during it is
// removed (the DDS tests run one at a time: ctest's `dds` lock).
class SharedMemoryLeftovers {
 public:
  SharedMemoryLeftovers() : before_(shared_memory_entries()) {}
  ~SharedMemoryLeftovers();
  SharedMemoryLeftovers(const SharedMemoryLeftovers&) = delete;
  SharedMemoryLeftovers& operator=(const SharedMemoryLeftovers&) = delete;
  // What came since the start.
  std::set<std::string> since() const;

 private:
  std::set<std::string> before_;
};

// `command` run by /bin/sh, stopped after `deadline_s`.
RunResult sh(const std::string& command, int deadline_s = 900);
// The build tree these tests belong to (build/, of build/bin/magdot).
std::string build_dir();

// `magdot security init DIR`, then one identity per program of the data
// flow (docs/security.md): acquisition, calibration, tracking, body_model,
// recorder (reads the angles and the skeleton), health (reads the status),
// and snoop (reads the status only: valid, but not for the angles). Throws
// when a step fails. Returns DIR.
std::string make_security_domain(const std::string& dir);

// Two angle CSVs row by row, matched by time and joint (whatever their
// order): the rows compared, the largest θ difference, and the first row of
// `a_csv` that `b_csv` lacks or a difference in the number of rows ("" when
// the two hold the same rows).
struct AngleMatch {
  size_t rows = 0;
  double worst_theta_deg = 0.0;
  double worst_theta_in_sigma = 0.0;  // the largest |Δθ| / σθ of b's row (rows with a σ)
  std::string mismatch;
};
AngleMatch compare_angles(const std::string& a_csv, const std::string& b_csv);

}  // namespace magdot::test
