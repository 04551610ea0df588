// The bad-input matrix of docs/limits.md: every verb of `magdot` given the
// classes of bad input a user meets (missing, directory, empty, garbage,
// truncated, wrong columns, non-finite and huge numbers, duplicates, time
// going back, a 100 MB line, a 2 GB sparse file, a full disk). For each: the
// exit code, one line on stderr naming the file (and line and key where
// there is one), the output file untouched with no temporary left, and the
// peak memory under the case's limit (also enforced with RLIMIT_AS, so a
// regression fails instead of swapping). The table it measures is the one
// in docs/limits.md: the test fails when they differ, and
// MAGDOT_UPDATE_DOCS=1 writes it there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "support/test_support.h"

namespace magdot::test {
namespace {

namespace fs = std::filesystem;

constexpr bool kSanitized = kSanitizedBuild;

// What every case may use at most: resident memory (a sanitizer's shadow
// and quarantine need more), and address space under RLIMIT_AS (the
// libraries' mappings included).
constexpr long kMaxRss_MB = kSanitized ? 512 : 128;
constexpr long kAddressSpace_MB = 1024;

const char* kPrecious = "precious: an earlier result\n";

struct Case {
  std::string verb, input;  // the row of the table
  std::function<std::vector<std::string>(const std::string& dir)> args;  // sets its files up in `dir`
  int exit_code = 1;
  std::string says;  // a regex the stderr line matches, DIR for the case's directory
  std::string fsize;  // a file-size limit (a full disk), or empty
};

struct Files {
  std::string rig, session, cal, scenario, truth, replay, bias;
};

const Files& files() {
  static const Files f = [] {
    const CalibratedSession e = elbow_sweep("limits", 3, 2, 1);
    return Files{e.rig, e.session, e.cal, e.scenario, e.truth, e.replay, e.dir + "/bias.csv"};
  }();
  return f;
}

std::string put(const std::string& dir, const std::string& name, const std::string& text) {
  write_file(dir + "/" + name, text);
  return dir + "/" + name;
}

std::string sparse(const std::string& dir, const std::string& name, long bytes) {
  const std::string p = dir + "/" + name;
  std::ofstream(p).close();
  fs::resize_file(p, static_cast<uintmax_t>(bytes));
  return p;
}

std::string long_line(const std::string& dir, const std::string& name, const std::string& header) {
  const std::string p = dir + "/" + name;
  {
    std::ofstream f(p);
    f << header << "\n" << std::string(100L << 20, '1') << "\n";
    if (!f.flush()) throw std::runtime_error("cannot write " + p);
  }
  // The case is only what it says if the file is.
  if (fs::file_size(p) < (100UL << 20))
    throw std::runtime_error(p + " holds " + std::to_string(fs::file_size(p)) + " bytes, not the 100 MB line");
  return p;
}

std::string first_lines(const std::string& path, int n) {
  std::istringstream in(read_file(path));
  std::string line, out;
  for (int i = 0; i < n && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

std::string replaced(const std::string& path, const std::string& from, const std::string& to) {
  std::string s = read_file(path);
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error(path + " has no '" + from + "'");
  return s.replace(at, from.size(), to);
}

// `path`'s text with the first number of the first list after `key`
// replaced by `value`.
std::string with_first_number_after(const std::string& path, const std::string& key, const std::string& value) {
  std::string s = read_file(path);
  const auto at = s.find('[', s.find(key)) + 1;
  return s.replace(at, s.find_first_of(",]", at) - at, value);
}

// The output every case writes to, holding an earlier result.
std::string out(const std::string& dir, const std::string& name = "out.csv") {
  return put(dir, name, kPrecious);
}

std::vector<Case> cases() {
  const Files& f = files();
  const std::string raw_header = first_lines(f.session, 1).substr(0, first_lines(f.session, 1).size() - 1);
  std::vector<Case> c;
  auto add = [&](std::string verb, std::string input, decltype(Case::args) args, std::string says, int code = 1,
                 std::string fsize = "") { c.push_back({verb, input, args, code, says, fsize}); };
  // rig check
  add("rig check", "missing file", [](auto d) { return std::vector<std::string>{"rig", "check", d + "/none.yaml"}; },
      "^magdot: DIR/none\\.yaml: cannot open: No such file or directory$");
  add("rig check", "a directory", [](auto d) { return std::vector<std::string>{"rig", "check", d}; },
      "^magdot: DIR: is a directory, not a file$");
  add("rig check", "empty", [](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", "")}; },
      "^magdot: DIR/r\\.yaml: expected a mapping");
  add("rig check", "garbage bytes",
      [](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", "\x01\x02{{[: \xff\n")}; },
      "^magdot: DIR/r\\.yaml:1: units: missing$");
  add("rig check", "truncated",
      [&](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", first_lines(f.rig, 14))}; },
      "^magdot: DIR/r\\.yaml:\\d+: units\\[\\w+\\]\\.");
  add("rig check", "no joints key",
      [&](auto d) {
        std::string s = read_file(f.rig);
        return std::vector<std::string>{"rig", "check", put(d, "r.yaml", s.substr(0, s.find("joints:")))};
      },
      "^$", 0);  // units without joints: a rig to calibrate units on
  add("rig check", "a key twice",
      [&](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", replaced(f.rig, "dof: 1", "dof: 1\n    dof: 2"))}; },
      "^magdot: DIR/r\\.yaml:\\d+: joints\\[0\\]\\.dof: duplicate key$");
  add("rig check", "dof 2^32+1",
      [&](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", replaced(f.rig, "dof: 1", "dof: 4294967297"))}; },
      "^magdot: DIR/r\\.yaml:\\d+: joints\\[elbow\\]\\.dof: must be in 1\\.\\.2 \\(got 4294967297\\)$");
  add("rig check", "an id with YAML characters",
      [&](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", replaced(f.rig, "id: elbow\n", "id: 'el: bow #x'\n"))}; },
      "^magdot: DIR/r\\.yaml:\\d+: joints\\[0\\]\\.id: 'el: bow #x' is not an id");
  add("rig check", "a 2 GB sparse file",
      [](auto d) { return std::vector<std::string>{"rig", "check", sparse(d, "r.yaml", 2L << 30)}; },
      "^magdot: DIR/r\\.yaml: larger than 16 MB$");
  add("rig check", "nested 100 deep",
      [](auto d) { return std::vector<std::string>{"rig", "check", put(d, "r.yaml", "units: " + std::string(100, '[') + std::string(100, ']') + "\n")}; },
      "^magdot: DIR/r\\.yaml:1: units\\[0\\]\\[0\\]\\[0\\]: nested deeper than 64 levels$");
  // recording info
  add("recording info", "missing file", [](auto d) { return std::vector<std::string>{"recording", "info", d + "/none.csv"}; },
      "^magdot: DIR/none\\.csv: cannot open: No such file or directory$");
  add("recording info", "a directory", [](auto d) { return std::vector<std::string>{"recording", "info", d}; },
      "^magdot: DIR: is a directory, not a file$");
  add("recording info", "empty", [](auto d) { return std::vector<std::string>{"recording", "info", put(d, "s.csv", "")}; },
      "^magdot: DIR/s\\.csv: empty file: no header line$");
  add("recording info", "wrong columns",
      [](auto d) { return std::vector<std::string>{"recording", "info", put(d, "s.csv", "a,b\n1,2\n")}; },
      "^magdot: DIR/s\\.csv:1: header has no column 't_s'$");
  add("recording info", "NaN field",
      [&](auto d) {
        std::string s = first_lines(f.session, 3);
        s.replace(s.rfind(','), std::string::npos, ",nan\n");
        return std::vector<std::string>{"recording", "info", put(d, "s.csv", s)};
      },
      "^magdot: DIR/s\\.csv:3: temp_C: not a finite number: 'nan'$");
  add("recording info", "time going back",
      [&](auto d) {
        // The second frame time's rows before the first's.
        std::istringstream in(first_lines(f.session, 41));
        std::string header, line;
        std::getline(in, header);
        std::vector<std::string> rows;
        while (std::getline(in, line)) rows.push_back(line + "\n");
        std::string s = header + "\n";
        for (size_t i = 0; i < rows.size(); ++i) s += rows[(i + rows.size() / 2) % rows.size()];
        return std::vector<std::string>{"recording", "info", put(d, "s.csv", s)};
      },
      "^magdot: DIR/s\\.csv:22: t_s: time goes backwards");
  add("recording info", "a 100 MB line",
      [raw_header](auto d) { return std::vector<std::string>{"recording", "info", long_line(d, "s.csv", raw_header)}; },
      "^magdot: DIR/s\\.csv:2: line longer than 1 MB$");
  add("recording info", "a 2 GB sparse file",
      [](auto d) { return std::vector<std::string>{"recording", "info", sparse(d, "s.csv", 2L << 30)}; },
      "^magdot: DIR/s\\.csv:1: line longer than 1 MB$");
  // simulate and crlb: the scenario's numbers
  const std::string hold = "motions: {elbow: [{hold: {theta_deg: 10, duration_s: 1}}]}\n";
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> scenario_cases{
      {"duration_s: 1e300", {hold + "duration_s: 1e300\n", "duration_s: must be at most 86400 s$"}},
      {"cycles: 1e10", {"motions: {elbow: [{sweep: {from_deg: 0, to_deg: 90, period_s: 2, cycles: 1e10}}]}\n",
                        "motions\\.elbow\\[0\\]\\.sweep\\.cycles: must be in 1\\.\\.1000000 \\(got 1e10\\)$"}},
      {"period_s: 1e308", {"motions: {elbow: [{sweep: {from_deg: 0, to_deg: 90, period_s: 1e308}}]}\n",
                           "motions\\.elbow\\[0\\]\\.sweep\\.period_s: must be at most 86400 s$"}},
      {"thermal_s: 1e300", {hold + "calibration: {thermal_s: 1e300}\n", "calibration\\.thermal_s: must be at most 86400 s$"}},
      {"an unknown key", {hold + "speed: 3\n", "speed: unknown key"}},
      {"a key twice", {hold + "duration_s: 1\nduration_s: 2\n", "duration_s: duplicate key$"}},
  };
  for (const auto& [what, yaml_says] : scenario_cases) {
    const std::string yaml = yaml_says.first, says = yaml_says.second;
    add("simulate", what,
        [&, yaml](auto d) {
          fs::create_directories(d + "/o");
          put(d, "o/session.csv", kPrecious);
          return std::vector<std::string>{"simulate", "--rig", f.rig, "--scenario", put(d, "s.yaml", yaml), "--out", d + "/o"};
        },
        "^magdot: DIR/s\\.yaml:\\d+: " + says);
    add("crlb", what,
        [&, yaml](auto d) {
          return std::vector<std::string>{"crlb", "--rig", f.rig, "--scenario", put(d, "s.yaml", yaml), "--out", out(d)};
        },
        "^magdot: DIR/s\\.yaml:\\d+: " + says);
  }
  // crlb's motion noise: a list needs its windows' length, and each is a number
  add("crlb", "a motion noise per window without --motion-noise-window",
      [&, hold](auto d) {
        return std::vector<std::string>{"crlb", "--rig", f.rig, "--scenario", put(d, "s.yaml", hold), "--smooth",
                                        "full", "--motion-noise", "1e4,2e5", "--out", out(d)};
      },
      "^magdot: --motion-noise-window: a motion noise per window needs the windows' length in seconds$");
  add("crlb", "a motion noise list with an empty entry",
      [&, hold](auto d) {
        return std::vector<std::string>{"crlb", "--rig", f.rig, "--scenario", put(d, "s.yaml", hold), "--smooth",
                                        "full", "--motion-noise", "1e4,,2e5", "--motion-noise-window", "20", "--out",
                                        out(d)};
      },
      "^magdot: --motion-noise: must be a number > 0, a list of them \\(Q1,Q2,\\.\\.\\.\\)", 105);
  // calibrate
  add("calibrate thermal", "missing input",
      [&](auto d) { return std::vector<std::string>{"calibrate", "thermal", "--rig", f.rig, "--input", d + "/none.csv", "--out", out(d, "cal.yaml")}; },
      "^magdot: DIR/none\\.csv: cannot open: No such file or directory$");
  add("calibrate bias", "a unit that is a scalar",
      [&](auto d) {
        return std::vector<std::string>{"calibrate", "bias", "--rig", f.rig, "--input", f.session, "--cal",
                                        put(d, "in.yaml", "magdot_calibration: 1\nunits:\n  elbow_p: 3\n"), "--out", out(d, "cal.yaml")};
      },
      "^magdot: DIR/in\\.yaml:3: units\\.elbow_p: expected a mapping of calibration steps$");
  add("calibrate bias", "k_per_C: 1e308",
      [&](auto d) {
        return std::vector<std::string>{"calibrate", "bias", "--rig", f.rig, "--input", f.session, "--cal",
                                        put(d, "in.yaml", with_first_number_after(f.cal, "k_per_C:", "1e308")), "--out", out(d, "cal.yaml")};
      },
      "^magdot: DIR/in\\.yaml:\\d+: units\\.elbow_\\w+\\.thermal\\.k_per_C\\[0\\]: outside ±0\\.05$");
  add("calibrate show", "an all-zero soft_iron",
      [&](auto d) {
        std::string s = read_file(f.cal);
        const auto at = s.find("[", s.find("soft_iron:")) + 1;
        s.replace(at, s.find(']', at) - at, "0, 0, 0, 0, 0, 0, 0, 0, 0");
        return std::vector<std::string>{"calibrate", "show", put(d, "in.yaml", s)};
      },
      "^magdot: DIR/in\\.yaml:\\d+: units\\.elbow_\\w+\\.iron\\.soft_iron\\[0\\]: singular");
  add("calibrate iron", "--cal X --out X, a bad recording",
      [&](auto d) {
        const std::string x = put(d, "cal.yaml", read_file(f.cal));
        return std::vector<std::string>{"calibrate", "iron", "--rig", f.rig, "--input", put(d, "s.csv", "t_s\n1\n"), "--cal", x, "--out", x};
      },
      "^magdot: DIR/s\\.csv:1: header has no column 'unit'$");
  add("calibrate bias", "--cal X --out X, a full disk",
      [&](auto d) {
        const std::string x = put(d, "cal.yaml", read_file(f.cal));
        return std::vector<std::string>{"calibrate", "bias", "--rig", f.rig, "--input", f.bias, "--cal", x, "--out", x};
      },
      "^magdot: DIR/cal\\.yaml: write failed: File too large$", 1, "1024");
  add("calibrate show", "YAML syntax",
      [](auto d) { return std::vector<std::string>{"calibrate", "show", put(d, "in.yaml", "units: [\n")}; },
      "^magdot: DIR/in\\.yaml:\\d+: YAML syntax");
  // calibrate skin: its windows and joint
  auto skin = [&](std::string joint, std::string zero, std::string landmark) {
    return [&f, joint, zero, landmark](auto d) {
      // The case's own names for the rig and the recording, so the refusal reads the same anywhere.
      fs::create_symlink(f.session, d + "/s.csv");
      return std::vector<std::string>{"calibrate", "skin", "--rig", put(d, "r.yaml", read_file(f.rig)), "--cal", f.cal,
                                      "--input", d + "/s.csv",
                                      "--joint", joint, "--zero", zero, "--landmark", landmark, "--out",
                                      out(d, "cal.yaml")};
    };
  };
  add("calibrate skin", "an unknown joint", skin("knee", "0:1", "2:3:90"), "^magdot: DIR/r\\.yaml: --joint: unknown joint 'knee'$");
  add("calibrate skin", "a window ending before it starts", skin("elbow", "3:1", "2:3:90"),
      "^magdot: --zero: the window must end after it starts$");
  add("calibrate skin", "a landmark angle NaN", skin("elbow", "0:1", "2:3:nan"),
      "^magdot: --landmark: '2:3:nan' is not of the form T2:T3:DEG\\[:PHI\\]$");
  add("calibrate skin", "a landmark of five numbers", skin("elbow", "0:1", "2:3:90:0:1"),
      "^magdot: --landmark: '2:3:90:0:1' is not of the form T2:T3:DEG\\[:PHI\\]$");
  add("calibrate skin", "a hinge's landmark with a φ", skin("elbow", "0:1", "2:3:90:0"),
      "^magdot: --landmark: joint 'elbow' is a hinge: its landmark has no φ \\(T2:T3:DEG\\)$");
  add("calibrate skin", "a window past the recording", skin("elbow", "1000:1001", "1002:1003:90"),
      "^magdot: DIR/s\\.csv: --zero: only 0 estimates of 'elbow' in the window$");
  // echo: refused before any participant is made
  add("echo", "an unknown topic", [](auto d) { return std::vector<std::string>{"echo", "magdot/nothing", "--out", out(d)}; },
      "^magdot: TOPIC: magdot/nothing not in \\{", 105);
  add("echo", "--timeout -1", [](auto d) { return std::vector<std::string>{"echo", "magdot/joint_angles", "--timeout", "-1", "--out", out(d)}; },
      "^magdot: --timeout: Value -1 not in range 0", 105);
  add("echo", "--out in a missing directory",
      [](auto d) { return std::vector<std::string>{"echo", "magdot/joint_angles", "--timeout", "1", "--out", d + "/none/x.csv"}; },
      "^magdot: DIR/none/x\\.csv: cannot write: No such file or directory$");
  // health and security: refused before any participant or key is made
  add("health", "--max-age -1",
      [](auto) { return std::vector<std::string>{"health", "tracking", "--max-age", "-1"}; },
      "^magdot: --max-age: Value -1 not in range", 105);
  add("security add", "no authority in DIR",
      [](auto d) { return std::vector<std::string>{"security", "add", d + "/none", "tracking", "--subscribe", "magdot/raw"}; },
      "^magdot: DIR/none: no certificate authority here \\(magdot security init DIR/none\\)$");
  add("security add", "a name that is not an id",
      [](auto d) { return std::vector<std::string>{"security", "add", d, "a b", "--subscribe", "magdot/raw"}; },
      "^magdot: NAME: 'a b' is not an id");
  add("security add", "a topic not of MagDot",
      [](auto d) { return std::vector<std::string>{"security", "add", d, "tracking", "--subscribe", "rt/chatter"}; },
      "^magdot: --subscribe: 'rt/chatter' is not a magdot/ topic$");
  // record: refused before a byte is read, the old output untouched
  add("record", "a missing device",
      [&](auto d) { return std::vector<std::string>{"record", "--rig", f.rig, "--serial", d + "/none", "--out", out(d)}; },
      "^magdot: DIR/none: --serial: cannot open: No such file or directory$");
  add("record", "a file, not a serial device",
      [&](auto d) { return std::vector<std::string>{"record", "--rig", f.rig, "--serial", put(d, "s.csv", "x"), "--out", out(d)}; },
      "^magdot: DIR/s\\.csv: --serial: not a serial device: Inappropriate ioctl for device$");
  add("record", "a baud rate termios lacks",
      [&](auto d) {
        return std::vector<std::string>{"record", "--rig", f.rig, "--serial", "/dev/null", "--baud", "12345", "--out", out(d)};
      },
      "^magdot: /dev/null: --baud: 12345 is not a rate termios sets");
  add("rig check", "a hardware_id twice",
      [&](auto d) {
        std::string s = replaced(f.rig, "  - id: elbow_d", "  - id: elbow_d\n    hardware_id: 1");
        return std::vector<std::string>{"rig", "check", put(d, "r.yaml", s)};
      },
      "^magdot: DIR/r\\.yaml:\\d+: units\\[elbow_d\\]\\.hardware_id: hardware id 1 is also unit 'elbow_p''s$");
  add("rig check", "hardware_id 0",
      [&](auto d) {
        std::string s = replaced(f.rig, "  - id: elbow_d", "  - id: elbow_d\n    hardware_id: 0");
        return std::vector<std::string>{"rig", "check", put(d, "r.yaml", s)};
      },
      "^magdot: DIR/r\\.yaml:\\d+: units\\[elbow_d\\]\\.hardware_id: ");
  // localize and replay: the old output stays
  for (const char* verb : {"localize", "replay"}) {
    add(verb, "missing input",
        [&, verb](auto d) { return std::vector<std::string>{verb, "--rig", f.rig, "--cal", f.cal, "--input", d + "/none.csv", "--out", out(d)}; },
        "^magdot: DIR/none\\.csv: cannot open: No such file or directory$");
    add(verb, "an error mid-file",
        [&, verb](auto d) {
          std::string s = first_lines(f.session, 400) + "x,y\n";
          return std::vector<std::string>{verb, "--rig", f.rig, "--cal", f.cal, "--input", put(d, "s.csv", s), "--out", out(d)};
        },
        "^magdot: DIR/s\\.csv:401: expected \\d+ fields, found 2$");
    add(verb, "a full disk",
        [&, verb](auto d) { return std::vector<std::string>{verb, "--rig", f.rig, "--cal", f.cal, "--input", f.session, "--out", out(d)}; },
        "^magdot: DIR/out\\.csv: write failed: File too large$", 1, "4096");
  }
  // an MCAP file for replay: refused by the byte where it breaks
  add("replay", "a cut MCAP file",
      [&](auto d) {
        const std::string m = read_file(source_path("tests/fuzz/corpus/mcap/elbow_raw.mcap"));
        return std::vector<std::string>{"replay", "--rig", f.rig, "--cal", f.cal, "--input", put(d, "c.mcap", m.substr(0, 3000)),
                                        "--out", out(d)};
      },
      "^magdot: DIR/c\\.mcap: .*at byte \\d+");
  // export: the old output stays
  add("export", "an unknown joint",
      [&](auto d) {
        return std::vector<std::string>{"export", "--format", "bvh", "--rig", f.rig, "--input",
                                        put(d, "a.csv", "t_s,joint,theta_deg,phi_deg\n0,knee,1,\n"), "--out", out(d)};
      },
      "^magdot: DIR/a\\.csv:2: joint: unknown joint 'knee'");
  add("export", "frames not evenly spaced",
      [&](auto d) {
        return std::vector<std::string>{"export", "--format", "bvh", "--rig", f.rig, "--input",
                                        put(d, "a.csv", "t_s,joint,theta_deg,phi_deg\n0,elbow,1,\n0.02,elbow,2,\n0.1,elbow,3,\n"),
                                        "--out", out(d)};
      },
      "^magdot: DIR/a\\.csv: t_s: frames at .* the format needs evenly spaced frames$");
  add("export", "a skeleton without a segment",
      [&](auto d) {
        return std::vector<std::string>{"export", "--format", "mot", "--rig", f.rig, "--input",
                                        put(d, "k.csv", "t_s,body,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz\n0,b,proximal,0,0,0,1,0,0,0\n"),
                                        "--out", out(d)};
      },
      "^magdot: DIR/k\\.csv:2: segment: the frame at t_s 0\\.0+ has no segment 'distal'$");
  add("export", "a full disk",
      [&](auto d) { return std::vector<std::string>{"export", "--format", "mot", "--rig", f.rig, "--input", f.truth, "--out", out(d)}; },
      "^magdot: DIR/out\\.csv: write failed: File too large$", 1, "1024");
  // echo: refused before it joins the domain
  add("echo", "two topics as CSV",
      [&](auto d) { return std::vector<std::string>{"echo", "magdot/raw", "magdot/skeleton", "--out", out(d)}; },
      "^magdot: TOPIC: CSV takes one topic");
  add("echo", "MCAP to standard output",
      [&](auto d) { return std::vector<std::string>{"echo", "--format", "mcap", "magdot/raw"}; },
      "^magdot: --out: an MCAP file is written to a file, not standard output$");
  // eval
  add("eval", "θ = 1e308",
      [&](auto d) {
        const std::string head = first_lines(f.replay, 2);
        const std::string header = head.substr(0, head.find('\n'));
        std::string row = head.substr(head.find('\n') + 1);
        // The theta_deg field: as many commas before it in the row as in the header.
        const long commas = std::count(header.begin(), header.begin() + header.find("theta_deg"), ',');
        size_t at = 0;
        for (long i = 0; i < commas; ++i) at = row.find(',', at) + 1;
        row.replace(at, row.find(',', at) - at, "1e308");
        return std::vector<std::string>{"eval", "--truth", f.truth, "--angles", put(d, "a.csv", header + "\n" + row)};
      },
      "^magdot: DIR/a\\.csv:2: theta_deg: not an angle in degrees: 1e308$");
  add("eval", "a truth row twice",
      [&](auto d) {
        const std::string two = first_lines(f.truth, 2);
        return std::vector<std::string>{"eval", "--truth", put(d, "t.csv", two + two.substr(two.find('\n') + 1)), "--angles", f.replay};
      },
      "^magdot: DIR/t\\.csv:3: t_s: a second row of joint elbow at ");
  add("eval", "time going back",
      [&](auto d) {
        const std::string three = first_lines(f.truth, 3);
        const auto l1 = three.find('\n') + 1, l2 = three.find('\n', l1) + 1;
        return std::vector<std::string>{"eval", "--truth", put(d, "t.csv", three.substr(0, l1) + three.substr(l2) + three.substr(l1, l2 - l1)),
                                        "--angles", f.replay};
      },
      "^magdot: DIR/t\\.csv:3: t_s: joint elbow's time goes back to ");
  add("eval", "--skip nan",
      [&](auto) { return std::vector<std::string>{"eval", "--truth", f.truth, "--angles", f.replay, "--skip", "nan"}; },
      "^magdot: --skip: must be a finite number >= 0 \\(magdot --help for usage\\)$", 105);
  return c;
}

std::string escape_md(std::string s) {
  std::string o;
  for (char ch : s) {
    if (ch == '|') o += "\\|";
    else if (ch == '`') o += "'";
    else o += ch;
  }
  return o;
}

TEST(Limits, EveryBadInputIsRefusedInOneLineAndDestroysNothing) {
  const std::string root = scratch_dir("limits_matrix");
  std::string table = "| verb | input | exit | says |\n|---|---|---|---|\n";
  int n = 0;
  for (const Case& k : cases()) {
    const std::string dir = root + "/" + std::to_string(++n);
    fs::create_directories(dir);
    const std::vector<std::string> args = k.args(dir);
    // Every file of the case as it was, to see that none changed.
    std::map<std::string, std::string> before;  // the big inputs by name only
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file())
        before[e.path().string()] = fs::file_size(e.path()) < (1 << 20) ? read_file(e.path().string()) : "(big)";
    std::vector<std::string> wrapped{"--as=" + std::to_string(kAddressSpace_MB << 20)};
    if (!k.fsize.empty()) wrapped.push_back("--fsize=" + k.fsize);
    if (kSanitized) wrapped[0] = "--core=0";  // a sanitizer's shadow memory does not fit an address-space limit
    wrapped.push_back(MAGDOT_BIN);
    wrapped.insert(wrapped.end(), args.begin(), args.end());
    const RunResult r = Process("/usr/bin/prlimit", wrapped).finish(false, 120);
    const std::string what = k.verb + ", " + k.input;
    std::string err = r.err;
    for (size_t at; (at = err.find(dir)) != std::string::npos;) err.replace(at, dir.size(), "DIR");
    if (!err.empty() && err.back() == '\n') err.pop_back();
    EXPECT_EQ(r.exit_code, k.exit_code) << what << ": " << r.err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << what << ": more than one line: " << r.err;
    EXPECT_TRUE(std::regex_search(err, std::regex(k.says))) << what << ": says [" << err << "], expected " << k.says;
    EXPECT_LT(r.peak_rss_kb, kMaxRss_MB * 1024) << what;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string p = e.path().string();
      EXPECT_NE(e.path().filename().string().find(".tmp."), 0u) << what << ": a temporary left: " << p;
      if (e.is_regular_file() && before.count(p) && before[p] != "(big)") {
        EXPECT_EQ(read_file(p), before[p]) << what << ": changed " << p;
      }
      if (e.is_regular_file() && !before.count(p)) ADD_FAILURE() << what << ": wrote " << p;
    }
    table += "| " + k.verb + " | " + escape_md(k.input) + " | " + std::to_string(r.exit_code) + " | `" +
             escape_md(err) + "` |\n";
  }
  // The table in docs/limits.md, between its markers, is this one.
  const std::string doc_path = source_path("docs/limits.md");
  std::string doc = read_file(doc_path);
  const std::string begin = "<!-- bad-input matrix: begin -->\n", end = "<!-- bad-input matrix: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << doc_path;
  ASSERT_NE(e, std::string::npos) << doc_path;
  const std::string have = doc.substr(b + begin.size(), e - b - begin.size());
  if (const char* u = std::getenv("MAGDOT_UPDATE_DOCS"); u && std::string(u) == "1") {
    write_file(doc_path, doc.replace(b + begin.size(), e - b - begin.size(), table));
  } else {
    EXPECT_EQ(have, table) << doc_path << " is not the measured table: run MAGDOT_UPDATE_DOCS=1 ctest -R Limits";
  }
  std::printf("%d bad inputs, each refused in one line, nothing destroyed\n", n);
}

// crlb streams its bound frame by frame: half an hour of the elbow at 200 Hz
// (360 001 frames) in the memory of a few, under the address-space limit.
TEST(Limits, CrlbOfALongScenarioStaysInFlatMemory) {
  const std::string dir = scratch_dir("limits_crlb");
  const std::string scenario = put(dir, "long.yaml",
                                   "rate_hz: 200\nmotions: {elbow: [{sweep: {from_deg: 0, to_deg: 120, period_s: 4, "
                                   "cycles: 450}}]}\n");
  std::vector<std::string> args{"--as=" + std::to_string(kAddressSpace_MB << 20)};
  if (kSanitized) args[0] = "--core=0";
  args.insert(args.end(), {MAGDOT_BIN, "crlb", "--rig", files().rig, "--scenario", scenario, "--out", dir + "/b.csv"});
  const RunResult r = Process("/usr/bin/prlimit", args).finish(false, 600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(csv_rows(dir + "/b.csv").size(), 360001u);
  EXPECT_LT(r.peak_rss_kb, kMaxRss_MB * 1024);
  std::printf("crlb over 360001 frames: peak RSS %.1f MB (limit %ld MB, address space %ld MB)\n",
              r.peak_rss_kb / 1024.0, kMaxRss_MB, kAddressSpace_MB);
}

}  // namespace
}  // namespace magdot::test
