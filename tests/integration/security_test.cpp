// DDS Security end to end: `magdot security` makes a CA, the governance and
// one identity per participant, with permissions that follow the data flow;
// the live elbow then runs secured and gives replay's angles, while plain
// participants on the same domain (Fast DDS and Cyclone DDS) receive
// nothing and what they publish is not delivered, a participant with a
// valid certificate but no permission gets no reader or writer, and the
// loopback traffic holds no id or rig text in clear (it does when open).
#include <gtest/gtest.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <net/if.h>
#include <netpacket/packet.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <thread>

#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

std::string domain() { return std::to_string(60 + ::getpid() % 40); }

// Every packet on the loopback interface while it stands (root: a raw
// socket), at most 64 MB.
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll a{};
    a.sll_family = AF_PACKET;
    a.sll_protocol = htons(ETH_P_ALL);
    a.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    thread_ = std::thread([this] {
      char buf[65536];
      while (!stop_) {
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n > 0 && bytes_.size() < (64u << 20)) bytes_.append(buf, static_cast<size_t>(n));
      }
    });
  }
  ~LoopbackCapture() { stop(); }
  std::string stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return bytes_;
  }

 private:
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string bytes_;
};

struct ElbowRun {
  std::string wire, log, lonely;
  size_t angles = 0;
  long open_received = -1, cyclone_rows = -1, calibration_received = -1, acquisition_published = -1;
};

// The live elbow `e` on loopback UDP only (no shared memory, so the capture
// sees everything), secured with the identities of `sec` unless it is "",
// with outsiders beside it when secured; the angles go to e.dir/NAME.csv.
ElbowRun run_elbow(const CalibratedSession& e, const std::string& sec, const std::string& name) {
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", source_path("deploy/profiles/loopback_udp.xml").c_str(), 1);
  ::setenv("CYCLONEDDS_URI", kCycloneLoopback, 1);
  const std::string d = domain();
  ::setenv("MAGDOT_DOMAIN", d.c_str(), 1);
  auto with = [&](const std::string& who, std::vector<std::string> args) {
    if (!sec.empty()) args.insert(args.end(), {"--security", sec + "/" + who});
    return args;
  };
  ElbowRun run;
  LoopbackCapture capture;
  std::optional<Process> open_echo, cyclone, forger;
  std::string outsiders;
  if (!sec.empty()) {
    // A plain Fast DDS reader and a Cyclone one; an identity without the
    // permission to read the angles, or to publish raw frames.
    open_echo.emplace("magdot", std::vector<std::string>{"echo", "magdot/joint_angles", "--timeout", "300", "--out",
                                                          e.dir + "/open.csv"});
    cyclone.emplace(MAGDOT_CYCLONE_PEER, std::vector<std::string>{"angles", e.dir + "/cyclone.csv", "3", "20"});
    const RunResult snoop = Process("magdot", with("snoop", {"echo", "magdot/joint_angles", "--timeout", "5", "--out",
                                                             e.dir + "/snoop.csv"})).finish(false, 60);
    const RunResult forge = Process("magdot-acquisition", with("snoop", {"--rig", e.rig, "--input", e.session,
                                                                         "--speed", "0"})).finish(false, 60);
    // A secured service that waits for readers, the outsiders alone beside
    // it: its reason names them as not authenticated.
    run.lonely = Process("magdot-acquisition", with("acquisition", {"--rig", e.rig, "--input", e.session,
                                                                    "--wait-subscribers", "1", "--wait-timeout",
                                                                    "3"})).finish(false, 60).err;
    outsiders = snoop.err + forge.err + run.lonely;
    // Plain writers of raw frames and a calibration: Fast DDS, then Cyclone.
    forger.emplace("magdot-acquisition", std::vector<std::string>{"--rig", e.rig, "--input", e.session, "--speed",
                                                                  "1"});
  }
  Process echo("magdot", with("recorder", {"echo", "magdot/joint_angles", "--idle", "2", "--timeout", "120", "--out",
                                           e.dir + "/" + name + ".csv"}));
  Process tracking("magdot-tracking", with("tracking", {"--rig", e.rig, "--wait-subscribers", "1", "--reorder-window",
                                                        "5"}));
  Process calibration("magdot-calibration", with("calibration", {"--rig", e.rig, "--cal", e.cal, "--wait-subscribers",
                                                                 "1"}));
  Process acquisition("magdot-acquisition", with("acquisition", {"--rig", e.rig, "--input", e.session, "--speed", "0",
                                                                 "--wait-subscribers", "1"}));
  const RunResult acq = acquisition.finish(false, 120);
  const RunResult ech = echo.finish(false, 150);
  const RunResult trk = tracking.finish(true, 10), cal = calibration.finish(true, 10);
  run.log = acq.err + ech.err + trk.err + cal.err + outsiders;
  if (!sec.empty()) {
    const RunResult o = open_echo->finish(true, 10);
    const RunResult c = cyclone->finish(true, 30);
    forger->finish(true, 10);
    run.open_received = count_in(o.err, "echo", "received");
    run.cyclone_rows = static_cast<long>(csv_rows(e.dir + "/cyclone.csv").size());
    run.log += o.err + c.out + c.err;
  }
  run.wire = capture.stop();
  run.angles = read_angles(e.dir + "/" + name + ".csv").size();
  run.calibration_received = count_in(cal.err, "calibration", "received");
  run.acquisition_published = count_in(acq.err, "acquisition", "published");
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  return run;
}

TEST(Security, TheSecuredElbowGivesReplaysAnglesAndNoOneElseReadsThem) {
  const CalibratedSession e = elbow_sweep("security", 7, 4, 1);
  const std::string dir = scratch_dir("security_ca") + "/domain";
  make_security_domain(dir);
  // A second init never replaces the CA.
  const RunResult r = run_magdot({"security", "init", dir});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not replaced"), std::string::npos) << r.err;

  // The open run: the capture sees the ids on the wire (it works).
  const ElbowRun open = run_elbow(e, "", "open");
  ASSERT_EQ(open.angles, read_angles(e.replay).size()) << open.log;
  EXPECT_NE(open.wire.find("elbow_p"), std::string::npos) << open.wire.size() << " bytes captured";

  const ElbowRun secured = run_elbow(e, dir, "secured");
  const AngleMatch m = compare_angles(e.dir + "/secured.csv", e.replay);
  ASSERT_EQ(m.mismatch, "") << secured.log;
  EXPECT_LE(m.worst_theta_deg, 2e-4);  // as open (services_test): the topics carry readings as float
  // Secured, the services say nothing of an open domain.
  EXPECT_EQ(secured.log.find("security off"), std::string::npos) << secured.log;
  // On the wire: no unit or joint id, no rig or calibration text.
  EXPECT_GT(secured.wire.size(), 10000u);
  for (const char* plain : {"elbow", "sensors_mm", "magdot_calibration", "k_per_C"})
    EXPECT_EQ(secured.wire.find(plain), std::string::npos) << "'" << plain << "' in clear on the wire";
  // The outsiders: a plain Fast DDS and a Cyclone DDS participant heard nothing;
  EXPECT_EQ(secured.open_received, 0) << secured.log;
  EXPECT_EQ(secured.cyclone_rows, 0) << secured.log;
  // the valid identity without the permission got no reader of the angles,
  // nor a writer of raw frames;
  EXPECT_NE(secured.log.find("magdot/joint_angles: cannot create a reader (the identity"), std::string::npos)
      << secured.log;
  EXPECT_NE(secured.log.find("magdot/raw: cannot create a writer (the identity"), std::string::npos) << secured.log;
  // a secured service waiting for readers with only them about says so;
  EXPECT_NE(secured.lonely.find("fewer than 1 readers of magdot/raw after 3 s; participants seen: "), std::string::npos)
      << secured.lonely;
  EXPECT_NE(secured.lonely.find("(not authenticated)"), std::string::npos) << secured.lonely;
  std::printf("a secured service waiting alone beside the outsiders:\n%s", secured.lonely.c_str());
  // and what the plain participants published was not delivered: calibration
  // received the secured acquisition's frames alone.
  EXPECT_EQ(secured.calibration_received, secured.acquisition_published) << secured.log;
  EXPECT_GT(secured.acquisition_published, 0);
  std::printf("secured: %zu angles as replay's (at most %.2g deg apart); %zu bytes on the wire, no id in clear "
              "(open: 'elbow_p' at byte %zu); plain Fast DDS reader %ld samples, Cyclone reader %ld; calibration "
              "received %ld frames, the secured acquisition published %ld\n",
              m.rows, m.worst_theta_deg, secured.wire.size(), open.wire.find("elbow_p"), secured.open_received,
              secured.cyclone_rows, secured.calibration_received, secured.acquisition_published);
}

}  // namespace
}  // namespace magdot::test
