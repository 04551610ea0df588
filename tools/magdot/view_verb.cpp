// magdot view: the body in 3D in a browser, live from magdot/skeleton,
// magdot/joint_angles and magdot/status, or a recorded skeleton played back
// with a time slider (docs/view.md). An HTTP and WebSocket server on
// 127.0.0.1 unless told otherwise; the page and three.js come from the
// build (no network needed).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/limits.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "verbs.h"
#include "view/http_server.h"
#include "view/view_model.h"

namespace magdot::cli {
namespace {

struct ViewOpts {
  std::string rig, bind = "127.0.0.1", playback, web;
  int port = 8080;
  double timeout_s = 0;
  int domain = -1;
};

// The page's files beside the program: BIN/../share/magdot/web (the build
// tree and an installed prefix alike).
std::string default_web_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "share/magdot/web").string();
}

void run_view(const ViewOpts& o) {
  const Rig rig = load_rig(o.rig);
  view::ViewModel model(rig);
  std::vector<view::SkeletonFrame> recording;
  if (!o.playback.empty()) recording = model.read_recording(o.playback);
  const std::string mode = o.playback.empty() ? "live" : "playback";
  const std::string body = model.body_message(mode);
  const std::string rec = recording.empty() ? std::string() : model.recording_message(recording);
  view::HttpServer server(o.bind, static_cast<unsigned short>(o.port), o.web.empty() ? default_web_dir() : o.web, [&] {
    std::vector<std::string> hello{body};
    if (!rec.empty()) hello.push_back(rec);
    return hello;
  });
  std::printf("magdot view: http://%s:%u/ (%s%s)\n", o.bind.c_str(), server.port(), mode.c_str(),
              recording.empty() ? "" : (", " + std::to_string(recording.size()) + " skeletons").c_str());
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  auto timed_out = [&] {
    return o.timeout_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o.timeout_s);
  };
  long skeletons = 0, angles = 0, statuses = 0;
  if (o.playback.empty()) {
    dds::Node node("magdot-view", dds::domain_from_env(o.domain));
    dds::Reader<msg::SkeletonPubSubType> skel(node, dds::kSkeletonTopic);
    dds::Reader<msg::JointAnglesPubSubType> ang(node, dds::kJointAnglesTopic);
    dds::Reader<msg::StatusPubSubType> stat(node, dds::kStatusTopic, dds::Durability::kLatched);
    std::vector<msg::JointAngles> batch;
    auto last_batch = std::chrono::steady_clock::now();
    while (!dds::stop_requested() && !timed_out()) {
      if (auto k = skel.pop(std::chrono::milliseconds(20))) {
        server.broadcast(model.skeleton_message(view::ViewModel::from_msg(*k)));
        ++skeletons;
      }
      while (auto a = ang.pop(std::chrono::milliseconds(0))) batch.push_back(*a), ++angles;
      while (auto s = stat.pop(std::chrono::milliseconds(0))) {
        server.broadcast(view::ViewModel::status_message(*s, static_cast<double>(dds::wall_clock_ns() - s->stamp_ns()) * 1e-9));
        ++statuses;
      }
      // The traces in batches: ten messages a second, not five hundred.
      if (!batch.empty() && std::chrono::steady_clock::now() - last_batch > std::chrono::milliseconds(100)) {
        server.broadcast(view::ViewModel::angles_message(batch));
        batch.clear();
        last_batch = std::chrono::steady_clock::now();
      }
    }
    std::fprintf(stderr, "view: received=%ld skeletons=%ld angles=%ld statuses=%ld dropped.overflow=%ld "
                 "lost.middleware=%ld pages=%d page_messages_dropped=%ld\n",
                 skeletons + angles + statuses, skeletons, angles, statuses,
                 static_cast<long>(skel.overflowed() + ang.overflowed() + stat.overflowed()),
                 static_cast<long>(skel.lost() + ang.lost() + stat.lost()), server.pages(), server.dropped());
    server.stop();
    dds::arm_exit_watchdog("magdot view");
    return;
  }
  while (!dds::stop_requested() && !timed_out()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::fprintf(stderr, "view: requests=%ld pages=%d\n", server.requests(), server.pages());
  server.stop();
}

}  // namespace

void add_view_verb(CLI::App& app) {
  auto o = std::make_shared<ViewOpts>();
  auto* c = app.add_subcommand("view", "The body in 3D in a browser: live, or a recorded skeleton (docs/view.md)");
  c->add_option("--rig", o->rig, "Rig YAML file with the body (config/rigs/body.yaml)")->required()->check(CLI::ExistingFile);
  c->add_option("--bind", o->bind, "Address to listen on (default 127.0.0.1: this machine only)");
  c->add_option("--port", o->port, "Port (default 8080; 0: any free port, printed)")->check(CLI::Range(0, 65535));
  c->add_option("--playback", o->playback, "A recorded skeleton (magdot echo magdot/skeleton CSV, or an MCAP file) "
                                           "to play back with a time slider, instead of the live topics")
      ->check(CLI::ExistingFile);
  c->add_option("--web", o->web, "Directory of the page's files (default: share/magdot/web beside the program)");
  c->add_option("--timeout", o->timeout_s, "Stop after this many seconds (default 0: at a signal)")
      ->check(CLI::Range(0.0, limits::kMaxDuration_s));
  dds::add_domain_option(*c, o->domain);
  dds::add_security_option(*c);
  c->callback([o] {
    dds::install_signal_handlers();
    dds::enable_exit_watchdog();
    run_view(*o);
  });
}

}  // namespace magdot::cli
