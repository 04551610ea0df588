// The containers for real: a Docker daemon of the test's own (its socket,
// its data root under the build tree, no iptables, no bridge), the image
// built from Debian itself (scripts/docker_image.sh: debootstrap, `docker
// import`, the runtime .deb; no registry), and deploy/docker-compose.yml up
// on the simulated body with the host's network confined to loopback. The
// build tree's `magdot echo` reads the skeleton from the host; it must sit
// where the simulator's body was. Each service reports healthy through
// `magdot health`; `down` leaves no container, and the daemon is stopped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "body_model/skeleton.h"
#include "common/results_csv.h"
#include "common/rig.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

namespace fs = std::filesystem;

// The test's own Docker daemon, stopped (and its data root removed) when it goes.
class Dockerd {
 public:
  Dockerd()
      : run_(scratch_dir("dockerd")),
        root_(build_dir() + "/docker-test-" + std::to_string(::getpid())),
        daemon_("/bin/sh", {"-c", "exec /usr/sbin/dockerd --host unix://" + run_ + "/docker.sock --data-root " + root_ +
                                      " --exec-root " + run_ + "/exec --pidfile " + run_ +
                                      "/docker.pid --iptables=false --ip-masq=false --bridge=none 2>&1"}) {
    ready_ = daemon_.wait_for_output("API listen on", 120);
  }
  ~Dockerd() {
    daemon_.finish(true, 60);
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  bool ready() const { return ready_; }
  // The environment a docker or docker-compose command needs for this daemon.
  std::string env() const { return "DOCKER_HOST=unix://" + run_ + "/docker.sock DOCKER=/usr/bin/docker "; }

 private:
  std::string run_, root_;
  Process daemon_;
  bool ready_ = false;
};

// skeleton.csv as (time in ms, segment) → position.
std::map<std::pair<long long, std::string>, Eigen::Vector3d> read_skeleton(const std::string& path) {
  std::map<std::pair<long long, std::string>, Eigen::Vector3d> out;
  for (const auto& row : csv_rows(path))
    out[{std::llround(std::stod(row.at(0)) * 1e3), row.at(2)}] =
        Eigen::Vector3d(std::stod(row.at(3)), std::stod(row.at(4)), std::stod(row.at(5)));
  return out;
}

// The identities of the compose file's security override (docs/security.md),
// readable by the image's user `uid`.
std::string make_identities(const std::string& dir, const std::string& uid) {
  make_security_domain(dir);
  // The services read their keys as the image's user; the CA's key stays root's.
  EXPECT_EQ(sh("chown -R " + uid + " '" + dir + "' && chown root '" + dir + "/ca.key' && chmod 755 '" + dir + "'")
                .exit_code,
            0);
  return dir;
}

// The body demo in containers, open or (with `secured`) with the compose
// file's security override.
void run_compose(bool secured) {
  Dockerd docker;
  ASSERT_TRUE(docker.ready()) << "dockerd did not come up";
  const std::string tag = "magdot:test-" + std::to_string(::getpid());
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = sh(docker.env() + "bash '" + source_path("scripts/docker_image.sh") + "' '" + build_dir() + "' " + tag);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::printf("image %s built in %.0f s\n", r.out.substr(0, r.out.find('\n')).c_str(), build_s);
  // No compiler in the image, and its user is not root.
  r = sh(docker.env() + "/usr/bin/docker run --rm --network none " + tag +
         " sh -c 'id -un; command -v g++ c++ cc gcc || true'");
  EXPECT_EQ(r.out, "magdot\n") << r.err;

  const std::string uid = sh(docker.env() + "/usr/bin/docker run --rm --network none " + tag + " id -u").out;
  const std::string sec = secured ? make_identities(scratch_dir("compose_security") + "/domain",
                                                    uid.substr(0, uid.find('\n')))
                                  : "";
  const std::string data = scratch_dir("compose_data");
  fs::permissions(data, fs::perms::all);  // the image's user writes there
  const std::string domain = std::to_string(100 + ::getpid() % 60);
  const std::string project = "magdot_test_" + std::to_string(::getpid());
  const std::string compose =
      docker.env() + "MAGDOT_IMAGE=" + tag + " MAGDOT_DATA='" + data + "' MAGDOT_DOMAIN=" + domain +
      (secured ? " MAGDOT_SECURITY_DIR='" + sec + "'" : std::string()) + " /usr/bin/docker-compose -p " + project +
      " -f '" + source_path("deploy/docker-compose.yml") + "' " +
      (secured ? "-f '" + source_path("deploy/docker-compose.secure.yml") + "' " : std::string());
  // The host's reader, on loopback like the containers (the test's profile).
  const std::string host_skeleton = data + "/host_skeleton.csv";
  std::vector<std::string> echo_args{"echo", "magdot/skeleton", "--domain", domain, "--idle", "10", "--timeout", "600",
                                     "--out", host_skeleton};
  if (secured) echo_args.insert(echo_args.end(), {"--security", sec + "/recorder"});
  Process echo("magdot", echo_args);
  r = sh(compose + "up -d 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // A service's container, and its exit code once it has ended.
  auto container = [&](const std::string& service) {
    const std::string ids = sh(compose + "ps -q " + service).out;
    return ids.substr(0, ids.find('\n'));
  };
  auto exit_of = [&](const std::string& service, int deadline_s) {
    const std::string id = container(service);
    if (id.empty()) return "no " + service + " container";
    const RunResult w = sh(docker.env() + "/usr/bin/docker wait " + id, deadline_s);
    return w.out + w.err;
  };
  // The recorders end 10 s after the last skeleton.
  EXPECT_EQ(exit_of("record-skeleton", 600), "0\n") << sh(compose + "logs 2>&1").out;
  const RunResult host = echo.finish(false, 60);
  EXPECT_EQ(host.exit_code, 0) << host.err;
  // A replay ends: the acquisition's exit line comes once its last frames
  // are acknowledged (or its end-of-input deadline has passed).
  EXPECT_EQ(exit_of("acquisition", 120), "0\n");

  // Every service was found healthy by its healthcheck at least once.
  for (const char* service : {"calibration", "tracking", "body-model"}) {
    r = sh(docker.env() + "/usr/bin/docker inspect --format '{{range .State.Health.Log}}{{.ExitCode}} {{end}}' " +
           container(service));
    EXPECT_NE((" " + r.out).find(" 0 "), std::string::npos) << service << ": probes " << r.out << r.err;
  }
  r = sh(compose + "logs acquisition tracking body-model 2>&1");
  const std::string logs = r.out;
  r = sh(compose + "down -v 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  r = sh(docker.env() + "/usr/bin/docker ps -aq");
  EXPECT_EQ(r.out, "") << "containers left after down";
  EXPECT_NE(logs.find("acquisition: received="), std::string::npos) << logs;
  EXPECT_EQ(logs.find("security off") == std::string::npos, secured) << logs;

  // The skeleton read on the host against the simulator's body: the truth
  // angles through the same body model.
  const Rig rig = load_rig(source_path("config/rigs/body.yaml"));
  const auto live = read_skeleton(host_skeleton);
  std::map<long long, int> segments_per_stamp;
  for (const auto& [key, p] : live) ++segments_per_stamp[key.first];
  // Every skeleton number between the first and the last read is there or
  // counted missing by the reader (the numbers follow the pacing joint's
  // frames, 50 Hz). Beside other work the pacing joint's angles can come
  // later than the others'; silent for longer than the body model's
  // Cadence::kPacingQuiet it is taken for quiet, those beats are passed
  // over, and the reader counts them (with 0.1 s, before kPacingQuiet:
  // 956 and 1001 read beside two busy loops; 835 and 854 in a suite run two
  // tests at a time; in the run looked into, every angle had come).
  ASSERT_FALSE(segments_per_stamp.empty());
  const long missing = count_in(host.err, "echo", "missing");
  const long span = (segments_per_stamp.rbegin()->first - segments_per_stamp.begin()->first) / 20 + 1;
  std::printf("host reader: %zu skeletons, %ld counted missing, numbers %ld\n", segments_per_stamp.size(), missing,
              span);
  EXPECT_EQ(static_cast<long>(segments_per_stamp.size()) + missing, span) << host.err;
  EXPECT_GT(segments_per_stamp.size(), 750u) << "20 s at 50 Hz";
  body_model::Skeleton truth(rig);
  std::map<double, std::vector<AngleRow>> by_time;
  for (const auto& a : read_angles(data + "/truth.csv")) by_time[a.t_s].push_back(a);
  std::vector<double> err_mm;
  std::map<std::string, double> worst_by_segment;
  for (const auto& [t, rows] : by_time) {
    for (const auto& a : rows) {
      body_model::JointReading jr;
      jr.t_s = t;
      jr.angles = {a.theta_deg, a.phi_deg.value_or(0.0)};
      truth.update(a.joint, jr);
    }
    const long long ms = std::llround(t * 1e3);
    if (!segments_per_stamp.count(ms)) continue;
    for (const auto& s : truth.segments()) {
      const auto it = live.find({ms, s.segment});
      if (it == live.end() || s.world.t.isZero()) continue;  // the root sits at the origin in both
      err_mm.push_back((it->second - s.world.t).norm());
      worst_by_segment[s.segment] = std::max(worst_by_segment[s.segment], err_mm.back());
    }
  }
  ASSERT_GT(err_mm.size(), 900u * 10);
  std::sort(err_mm.begin(), err_mm.end());
  auto pct = [&](double p) { return err_mm[static_cast<size_t>(p / 100.0 * (err_mm.size() - 1))]; };
  const double median = pct(50);
  std::printf("containers%s: %zu skeletons read on the host; segment position against the truth: median %.2f mm, "
              "p90 %.2f, p95 %.2f, p99 %.2f, p99.9 %.2f, worst %.2f mm\n",
              secured ? " (secured)" : "", segments_per_stamp.size(), median, pct(90), pct(95), pct(99), pct(99.9), err_mm.back());
  for (const auto& [segment, worst] : worst_by_segment) std::printf("  %s: worst %.1f mm\n", segment.c_str(), worst);
  // A segment's place is its joint centre: the hands and shanks carry the
  // errors of the two joints above them, and a skeleton is made when the
  // pacing joint's frame comes, each other joint at its nearest reading (up
  // to half a frame of the walk's motion away). Measured: median 2.1 mm,
  // p95 33 mm; the rare outlier is a joint's own (a restart of its track).
  EXPECT_LT(median, 5.0);
  EXPECT_LT(pct(95), 50.0);
}

TEST(Compose, TheBodyDemoRunsInContainersAndItsSkeletonSitsWhereTheBodyWas) {
  if (::geteuid() != 0) GTEST_SKIP() << "the test's own Docker daemon needs root";
  if (kSanitizedBuild) GTEST_SKIP() << "the image holds the Release build's package";
  run_compose(false);
}

// The same with the security override: one identity per service, mounted
// read-only; the host reads the skeleton as the recorder identity.
TEST(Compose, TheSecuredBodyDemoRunsInContainersToo) {
  if (::geteuid() != 0) GTEST_SKIP() << "the test's own Docker daemon needs root";
  if (kSanitizedBuild) GTEST_SKIP() << "the image holds the Release build's package";
  run_compose(true);
}

}  // namespace
}  // namespace magdot::test
