// BatchTracking (replay on several threads): the estimates one thread gives,
// in its order, the sink called on the calling thread alone; what the source
// or the sink throws comes out of run() once every thread has stopped.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <algorithm>
#include <thread>
#include <tuple>

#include "acquisition/sim/simulator.h"
#include "calibration/bias_fit.h"
#include "common/error.h"
#include "pipeline/batch_tracking.h"
#include "support/test_support.h"

namespace magdot::pipeline {
namespace {

const Rig& body() {
  static const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  return rig;
}

// The body demo's walk (20,020 unit frames) and its bias calibration.
struct Walk {
  calibration::Calibration cal;
  std::vector<UnitFrame> frames;
};
const Walk& walk() {
  static const Walk w = [] {
    const std::string dir = test::scratch_dir("batch_tracking_walk");
    test::write_file(dir + "/s.yaml", test::read_file(test::source_path("config/scenarios/body_demo.yaml")));
    sim::simulate_to_directory(body(), sim::load_scenario(dir + "/s.yaml", body()), dir);
    Walk x;
    x.cal.source = "batch_tracking_test";
    calibration::fit_bias(body(), dir + "/bias.csv", x.cal);
    RawRecordingReader reader(dir + "/session.csv", &body());
    for (UnitFrame f; reader.next(f);) x.frames.push_back(f);
    return x;
  }();
  return w;
}

const calibration::FrameCorrector& corrector() {
  static const calibration::FrameCorrector c(body(), &walk().cal);
  return c;
}

// The walk's first `count` frames, again and again later on (count < 0:
// without end); after `throw_after` frames, a bad line.
class WalkSource : public FrameSource {
 public:
  explicit WalkSource(long count, long throw_after = -1) : count_(count), throw_after_(throw_after) {}
  bool next(UnitFrame& f) override {
    if (count_ >= 0 && given_ == count_) return false;
    if (given_ == throw_after_) fail("session.csv", given_ + 2, "bx_uT", "not a number");
    const auto& w = walk().frames;
    const size_t n = w.size(), i = static_cast<size_t>(given_) % n;
    f = w[i];
    f.t_s += 20.02 * static_cast<double>(static_cast<size_t>(given_) / n);
    ++given_;
    return true;
  }
  double progress() const override { return count_ > 0 ? static_cast<double>(given_) / count_ : 0.0; }

 private:
  long count_, throw_after_, given_ = 0;
};

using Row = std::tuple<std::string, double, double, double, double>;

TrackingStage stage_into(std::vector<Row>& rows) {
  return TrackingStage(body(), &walk().cal, tracking::Method::kJoint, {},
                       [&rows](const Joint& j, double t, const tracking::JointEstimate& e) {
                         rows.emplace_back(j.id, t, e.angles.theta_deg, e.angles.phi_deg, e.sigma.sigma_theta_deg);
                       });
}

TEST(BatchTracking, SendsWhatOneThreadSendsInItsOrderOnTheCallingThread) {
  // A short last batch, and a source that ends with a full one.
  for (const long count : {12000L, static_cast<long>(4 * BatchTracking::kBatch)}) {
    std::vector<Row> one, three;
    auto s1 = stage_into(one);
    WalkSource a(count);
    for (UnitFrame f; a.next(f);) {
      corrector().apply(f);
      s1.feed(f);
    }
    s1.finish();

    auto s3 = stage_into(three);
    WalkSource b(count);
    const auto caller = std::this_thread::get_id();
    bool elsewhere = false;
    std::vector<double> progress;
    BatchTracking(b, corrector(), body(), s3).run(3, [&](double p) {
      elsewhere = elsewhere || std::this_thread::get_id() != caller;
      progress.push_back(p);
    });
    const size_t sent_before_finish = three.size();
    s3.finish();

    EXPECT_GT(one.size(), static_cast<size_t>(count) / 4) << count;
    EXPECT_TRUE(one == three) << count << ": " << one.size() << " estimates on one thread, " << three.size()
                              << " on three";
    EXPECT_GT(sent_before_finish, 0u);
    EXPECT_EQ(s3.counts().frames, count);
    EXPECT_EQ(s3.counts().pairs, s1.counts().pairs);
    EXPECT_EQ(s3.counts().unsolved, s1.counts().unsolved);
    EXPECT_FALSE(elsewhere) << "progress was told on another thread";
    ASSERT_FALSE(progress.empty());
    EXPECT_EQ(progress.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  }
}

TEST(BatchTracking, TheSinkIsCalledOnTheCallingThreadOnly) {
  WalkSource source(6000);
  const auto caller = std::this_thread::get_id();
  long calls = 0, elsewhere = 0;
  TrackingStage stage(body(), &walk().cal, tracking::Method::kJoint, {},
                      [&](const Joint&, double, const tracking::JointEstimate&) {
                        ++calls;
                        if (std::this_thread::get_id() != caller) ++elsewhere;
                      });
  BatchTracking(source, corrector(), body(), stage).run(2, {});
  EXPECT_GT(calls, 1000);
  EXPECT_EQ(elsewhere, 0);
}

// run() on a thread of its own, so one that never returns fails the test
// rather than hanging it (what it uses lives to the end of the process).
std::string error_of_run_within(std::chrono::seconds deadline, FrameSource& source, TrackingStage& stage) {
  std::promise<std::string> out;
  std::future<std::string> done = out.get_future();
  std::thread([&source, &stage, p = std::move(out)]() mutable {
    p.set_value(test::error_of([&] { BatchTracking(source, corrector(), body(), stage).run(3, {}); }));
  }).detach();
  if (done.wait_for(deadline) != std::future_status::ready) return "run() did not return";
  return done.get();
}

TEST(BatchTracking, WhatTheSourceThrowsComesOutOfRun) {
  walk();
  static WalkSource source(-1, 5000);
  static std::vector<Row> rows;
  static TrackingStage stage = stage_into(rows);
  EXPECT_EQ(error_of_run_within(std::chrono::seconds(120), source, stage), "session.csv:5002: bx_uT: not a number");
  EXPECT_LE(stage.counts().frames, 4096) << "only whole batches before the bad line are sent";
}

TEST(BatchTracking, WhatTheSinkThrowsStopsEveryThread) {
  walk();
  static WalkSource source(-1);  // without end
  static long calls = 0;
  static TrackingStage stage(body(), &walk().cal, tracking::Method::kJoint, {},
                             [](const Joint&, double, const tracking::JointEstimate&) {
                               if (++calls == 100) throw Error("out.csv: no space left on device");
                             });
  EXPECT_EQ(error_of_run_within(std::chrono::seconds(120), source, stage), "out.csv: no space left on device");
  EXPECT_EQ(calls, 100);
}

}  // namespace
}  // namespace magdot::pipeline
