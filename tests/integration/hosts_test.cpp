// The services on three hosts: network namespaces of the test's own, each
// joined by a veth pair to a bridge in a namespace of its own, addresses it
// picks (10.77.0.1–3/24), no route out, all removed at the end. Host A runs
// the acquisition, B calibration and tracking, C the body model and the
// recorders; once with multicast discovery, once with multicast off and
// the hosts as initial peers, once through a Discovery Server (`fastdds
// discovery` on B). Each time the angles and the skeleton are the very ones
// a single host makes.
#include <gtest/gtest.h>

#include <csignal>
#include <unistd.h>

#include <map>

#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

constexpr int kHosts = 3;
const char* const kAddress[kHosts] = {"10.77.0.1", "10.77.0.2", "10.77.0.3"};

void ip(const std::string& args) {
  const RunResult r = sh("ip " + args + " 2>&1");
  if (r.exit_code != 0) throw std::runtime_error("ip " + args + ": " + r.out);
}

// The three hosts and their bridge, removed when it goes.
class Hosts {
 public:
  Hosts() : tag_(std::to_string(::getpid() % 100000)) {
    ip("netns add " + bridge());
    ip("-n " + bridge() + " link add br0 type bridge");
    ip("-n " + bridge() + " link set br0 up");
    for (int h = 0; h < kHosts; ++h) {
      const std::string ns = name(h), in = "mdv" + std::to_string(h) + tag_, out = "mdb" + std::to_string(h) + tag_;
      ip("netns add " + ns);
      ip("link add " + in + " type veth peer name " + out);
      ip("link set " + in + " netns " + ns);
      ip("link set " + out + " netns " + bridge());
      ip("-n " + bridge() + " link set " + out + " master br0 up");
      ip("-n " + ns + " addr add " + kAddress[h] + "/24 dev " + in);
      ip("-n " + ns + " link set " + in + " up");
      ip("-n " + ns + " link set lo up");
      // Multicast stays on the link: the only route is the host's own /24 and this.
      ip("-n " + ns + " route add 224.0.0.0/4 dev " + in);
    }
  }
  ~Hosts() {
    for (int h = 0; h < kHosts; ++h) sh("ip netns del " + name(h) + " 2>/dev/null");
    sh("ip netns del " + bridge() + " 2>/dev/null");
  }
  std::string name(int h) const { return "md" + std::string(1, static_cast<char>('a' + h)) + tag_; }
  std::string bridge() const { return "mdx" + tag_; }

 private:
  std::string tag_;
};

// The Fast DDS profile of host `h` for a discovery mode: UDP alone (no
// shared memory: the namespaces share /dev/shm, which would bypass the
// network). No interface whitelist: a host has only its loopback and its
// veth, and Fast DDS 2.9's clients of a Discovery Server find no one with
// one (measured).
std::string profile(const std::string& mode, int h) {
  std::string builtin;
  if (mode == "peers") {
    builtin = "<metatrafficUnicastLocatorList><locator><udpv4><address>" + std::string(kAddress[h]) +
              "</address></udpv4></locator></metatrafficUnicastLocatorList><initialPeersList>";
    for (const char* a : kAddress) builtin += "<locator><udpv4><address>" + std::string(a) + "</address></udpv4></locator>";
    builtin += "</initialPeersList>";
  } else if (mode == "server") {
    builtin = "<discovery_config><discoveryProtocol>SUPER_CLIENT</discoveryProtocol><discoveryServersList>"
              "<RemoteServer prefix=\"44.53.00.5f.45.50.52.4f.53.49.4d.41\"><metatrafficUnicastLocatorList>"
              "<locator><udpv4><address>" + std::string(kAddress[1]) + "</address><port>11811</port></udpv4></locator>"
              "</metatrafficUnicastLocatorList></RemoteServer></discoveryServersList></discovery_config>";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
         "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles><transport_descriptors>"
         "<transport_descriptor><transport_id>veth</transport_id><type>UDPv4</type>"
         "<maxInitialPeersRange>32</maxInitialPeersRange>"
         "</transport_descriptor></transport_descriptors><participant profile_name=\"host\" is_default_profile=\"true\">"
         "<rtps><userTransports><transport_id>veth</transport_id></userTransports><useBuiltinTransports>false"
         "</useBuiltinTransports><builtin>" + builtin + "</builtin></rtps></participant></profiles></dds>\n";
}

// skeleton.csv's rows by their text after the time's column pair (t_s, body).
std::map<std::string, std::string> skeleton_rows(const std::string& path) {
  std::map<std::string, std::string> rows;
  for (const auto& r : csv_rows(path)) {
    std::string rest;
    for (size_t i = 3; i < r.size(); ++i) rest += r[i] + ",";
    rows[r.at(0) + "," + r.at(2)] = rest;
  }
  return rows;
}

const CalibratedSession& body() {
  static const CalibratedSession b = simulate_and_calibrate(
      "hosts_body", "config/rigs/body.yaml",
      "seed: 8\nrate_hz: 50\nduration_s: 4\n"
      "motions:\n"
      "  knee_l: [{gait: {style: walk, duration_s: 4}}]\n  knee_r: [{gait: {style: walk, duration_s: 4}}]\n"
      "  elbow_l: [{sweep: {from_deg: 10, to_deg: 45, period_s: 1, cycles: 4}}]\n"
      "  elbow_r: [{sweep: {from_deg: 45, to_deg: 10, period_s: 1, cycles: 4}}]\n"
      "calibration: {bias_s: 5, thermal_s: 120, iron_s: 60}\n");
  return b;
}

struct HostRun {
  std::string angles, skeleton, log;
  // Transit p50/p99 (µs) of each hop, by the stage it arrives at.
  std::map<std::string, std::pair<long, long>> latency;
};

// The body on hosts A (acquisition), B (calibration, tracking) and C (body
// model, recorders); `hosts` null: all on this host's loopback. With `sec`,
// each program runs as its identity of that `magdot security` directory.
HostRun run_body(const std::string& mode, const Hosts* hosts, const std::string& sec = "") {
  const CalibratedSession& e = body();
  const std::string dir = scratch_dir("hosts_" + mode);
  const std::string domain = std::to_string(20 + ::getpid() % 30);
  std::vector<std::string> env_of(kHosts);
  for (int h = 0; h < kHosts; ++h) {
    const std::string xml = dir + "/host" + std::to_string(h) + ".xml";
    write_file(xml, profile(mode, h));
    env_of[h] = "FASTRTPS_DEFAULT_PROFILES_FILE=" + (hosts ? xml : source_path("tests/support/fastdds_loopback.xml"));
  }
  const std::string bin = build_dir() + "/bin/";
  auto on = [&](int h, const std::string& program, std::vector<std::string> args) {
    std::vector<std::string> argv;
    if (hosts) argv = {"netns", "exec", hosts->name(h)};
    argv.insert(argv.end(), {"/usr/bin/env", env_of[h], "MAGDOT_DOMAIN=" + domain, program});
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  };
  const std::string launcher = hosts ? "/usr/sbin/ip" : "/usr/bin/env";
  auto start = [&](int h, const std::string& program, std::vector<std::string> args, const std::string& who) {
    if (!sec.empty()) args.insert(args.end(), {"--security", sec + "/" + who});
    std::vector<std::string> argv = on(h, bin + program, std::move(args));
    if (!hosts) argv.erase(argv.begin());  // env directly
    return std::make_unique<Process>(launcher, argv);
  };
  std::unique_ptr<Process> server;
  if (mode == "server" && hosts)
    server = std::make_unique<Process>(
        "/usr/sbin/ip", std::vector<std::string>{"netns", "exec", hosts->name(1), "/usr/bin/env", "-u",
                                                 "FASTRTPS_DEFAULT_PROFILES_FILE", "/usr/bin/fast-discovery-server",
                                                 "-i", "0", "-l", kAddress[1], "-p", "11811"});
  HostRun run;
  // The rows must not depend on timing: on a loaded machine a frame may
  // take seconds between hosts (3.5 s at p99 under the sanitizers, secured,
  // beside other work), so tracking's reorder window and the body model's
  // wait for slow joints are wide (the recorders outwait them), and the
  // sanitized build plays the session at half speed.
  auto angles = start(2, "magdot", {"echo", "magdot/joint_angles", "--idle", "10", "--timeout", "180", "--out",
                                    dir + "/angles.csv"}, "recorder");
  auto skeleton = start(2, "magdot", {"echo", "magdot/skeleton", "--idle", "10", "--timeout", "180", "--out",
                                      dir + "/skeleton.csv"}, "recorder");
  auto body_model = start(2, "magdot-body-model", {"--rig", e.rig, "--max-wait", "5", "--wait-subscribers", "1",
                                                   "--wait-timeout", "60"}, "body_model");
  auto tracking = start(1, "magdot-tracking", {"--rig", e.rig, "--reorder-window", "5", "--wait-subscribers", "2",
                                               "--wait-timeout", "60"}, "tracking");
  auto calibration = start(1, "magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--wait-subscribers", "1",
                                                     "--wait-timeout", "60"}, "calibration");
  const std::string speed = kSanitizedBuild ? "0.5" : "1";
  auto acquisition = start(0, "magdot-acquisition", {"--rig", e.rig, "--input", e.session, "--speed", speed,
                                                     "--wait-subscribers", "1", "--wait-timeout", "60"}, "acquisition");
  const RunResult acq = acquisition->finish(false, 180);
  const RunResult ang = angles->finish(false, 240), skel = skeleton->finish(false, 240);
  const RunResult bm = body_model->finish(true, 10), trk = tracking->finish(true, 10),
                  cal = calibration->finish(true, 10);
  // The server itself, not `fastdds discovery`'s wrapper, which would leave
  // it running when stopped; by SIGINT, the one signal on which it deletes
  // its participant: ended by SIGTERM it left its shared-memory segment in
  // /dev/shm, which the namespaces share with this host.
  if (server) {
    server->signal(SIGINT);
    const RunResult r = server->finish(false, 10);
    EXPECT_EQ(r.exit_code, 0) << "the Discovery Server did not end on SIGINT: " << r.err;
  }
  run.log = acq.err + cal.err + trk.err + bm.err + ang.err + skel.err;
  for (const auto& [stage, err] : {std::pair<std::string, std::string>{"calibration", cal.err}, {"tracking", trk.err},
                                   {"body_model", bm.err}})
    run.latency[stage] = {count_in(err, stage, "latency.p50_us"), count_in(err, stage, "latency.p99_us")};
  run.angles = dir + "/angles.csv";
  run.skeleton = dir + "/skeleton.csv";
  return run;
}

const HostRun& one_host() {
  static const HostRun one = run_body("single", nullptr);
  return one;
}

// Every angle and skeleton row of `r` equal to the single host's.
void same_as_one_host(const HostRun& r, const std::string& what) {
  const AngleMatch m = compare_angles(r.angles, one_host().angles);
  EXPECT_EQ(m.mismatch, "") << what << "\n" << r.log;
  EXPECT_EQ(m.worst_theta_deg, 0.0) << what;
  const auto single = skeleton_rows(one_host().skeleton), got = skeleton_rows(r.skeleton);
  size_t same = 0;
  for (const auto& [key, rest] : got) same += single.count(key) && single.at(key) == rest;
  EXPECT_EQ(got.size(), single.size()) << what << "\n" << r.log;
  EXPECT_EQ(same, single.size()) << what;
  std::printf("%s: %zu angles as on one host (at most %.2g deg apart), %zu of %zu skeleton rows as on one host; "
              "transit p50/p99: raw A->B %ld/%ld us, calibrated B->B %ld/%ld us, angles B->C %ld/%ld us\n",
              what.c_str(), m.rows, m.worst_theta_deg, same, single.size(), r.latency.at("calibration").first,
              r.latency.at("calibration").second, r.latency.at("tracking").first, r.latency.at("tracking").second,
              r.latency.at("body_model").first, r.latency.at("body_model").second);
  for (const auto& [stage, l] : r.latency) EXPECT_GT(l.first, 0) << what << ": no transit measured at " << stage;
}

TEST(Hosts, ThreeHostsInEveryDiscoveryModeGiveTheSingleHostsSkeleton) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const HostRun& one = one_host();
  const AngleMatch m1 = compare_angles(one.angles, body().replay);
  ASSERT_EQ(m1.mismatch, "") << one.log;
  // Readings travel as float, rounded by at most 6e-8 of themselves: up to
  // 3e-4 µT, 7.5e-4 of their σ (0.4 µT and more). A solve of the 60 readings
  // of a pair moves by at most sqrt(60) times that of its own σ, 6e-3 σ,
  // when every rounding leans the same way (measured: 1.3e-3 σ, 3e-3° on a
  // hip). Anything else, another calibration say, moves it by far more.
  EXPECT_LE(m1.worst_theta_in_sigma, 6e-3);
  std::printf("one host: %zu angles, at most %.2g deg (%.2g sigma) from replay's; transit p50/p99: raw %ld/%ld us, "
              "calibrated %ld/%ld us, angles %ld/%ld us\n",
              m1.rows, m1.worst_theta_deg, m1.worst_theta_in_sigma, one.latency.at("calibration").first, one.latency.at("calibration").second,
              one.latency.at("tracking").first, one.latency.at("tracking").second, one.latency.at("body_model").first,
              one.latency.at("body_model").second);
  const auto single = skeleton_rows(one.skeleton);
  ASSERT_GT(single.size(), 150u * 12) << one.log;
  Hosts hosts;
  for (const std::string mode : {"multicast", "peers", "server"}) same_as_one_host(run_body(mode, &hosts), mode);
}

// The body secured, one identity per program, on the three hosts: the
// open single host's very angles and skeleton. Known bug, outside the
// suite (`ctest -L known-hang`, tests/CMakeLists.txt): in 2 of 11 runs
// (2026-12-17/18, one beside two busy loops, one on an idle machine) a
// service found no reader on the next host within its 60 s
// (calibration on A no tracking on B; tracking on B no readers on C),
// with no middleware error logged. In 1 of 8 runs on 2026-12-18 the
// acquisition's reason for its failed wait named where: "participants
// seen: …, magdot-calibration (authentication pending), …": the DDS
// Security handshake of that one pair of participants never completed in
// 60 s, while every other pair authenticated. Why, within Fast DDS 2.9.1's
// handshake, is not found.
TEST(Hosts, DISABLED_TheSecuredBodyOnThreeHostsGivesTheOpenOnesSkeleton) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const std::string sec = make_security_domain(scratch_dir("hosts_security") + "/domain");
  Hosts hosts;
  const HostRun secured = run_body("multicast", &hosts, sec);
  EXPECT_EQ(secured.log.find("security off"), std::string::npos) << secured.log;
  same_as_one_host(secured, "secured, multicast");
}

}  // namespace
}  // namespace magdot::test
