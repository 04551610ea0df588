// Issue 16: the per-frame path allocates nothing in the steady state. This
// binary replaces the global operator new to count every heap allocation,
// then takes a calibrated knee recording frame by frame through what replay
// and the tracking service run: the recording's reader, calibration,
// weighting, pairing, the warm joint solve, its bound, the motion filter.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "acquisition/sim/simulator.h"
#include "calibration/bias_fit.h"
#include "calibration/frame_corrector.h"
#include "calibration/iron_calibration.h"
#include "calibration/thermal_fit.h"
#include "common/recording.h"
#include "pipeline/batch_tracking.h"
#include "pipeline/pipeline.h"
#include "support/test_support.h"

namespace {
std::atomic<long> g_allocations{0};

void* counted(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* counted_aligned(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace magdot {
namespace {

struct Session {
  Rig rig;
  calibration::Calibration cal;
  std::string dir;
};

// The knee's gait, simulated and calibrated (thermal, iron, bias) as the main job does.
const Session& knee() {
  static const Session s = [] {
    Session k{load_rig(test::source_path("config/rigs/knee.yaml")), {}, test::scratch_dir("allocation_knee")};
    const auto sc = sim::load_scenario(test::source_path("config/scenarios/knee_gait.yaml"), k.rig);
    sim::simulate_to_directory(k.rig, sc, k.dir);
    k.cal.source = "allocation_test";
    calibration::fit_thermal(k.rig, k.dir + "/thermal.csv", k.cal);
    calibration::fit_iron(k.rig, k.dir + "/iron.csv", k.cal);
    calibration::fit_bias(k.rig, k.dir + "/bias.csv", k.cal);
    return k;
  }();
  return s;
}

// Heap allocations over `measured` frames after `warm` frames.
long allocations_per_run(const tracking::SmoothingOptions& smoothing, long warm, long measured, long& estimates) {
  const Session& k = knee();
  RawRecordingReader reader(k.dir + "/session.csv", &k.rig);
  const calibration::FrameCorrector correct(k.rig, &k.cal);
  estimates = 0;
  double last_theta = 0;
  pipeline::TrackingStage stage(
      k.rig, &k.cal, tracking::Method::kJoint, {},
      [&](const Joint&, double, const tracking::JointEstimate& e) { ++estimates, last_theta = e.angles.theta_deg; },
      smoothing);
  UnitFrame f;
  for (long i = 0; i < warm && reader.next(f); ++i) {
    correct.apply(f);
    stage.feed(f);
  }
  const long before = g_allocations.load();
  const long estimates_before = estimates;
  long fed = 0;
  for (; fed < measured && reader.next(f); ++fed) {
    correct.apply(f);
    stage.feed(f);
  }
  const long allocated = g_allocations.load() - before;
  EXPECT_EQ(fed, measured) << "the recording is too short";
  EXPECT_GT(estimates - estimates_before, measured / 2 - 10) << "the frames gave no estimates";
  EXPECT_TRUE(std::isfinite(last_theta));
  return allocated;
}

TEST(Allocation, TheCountCanFail) {
  const long before = g_allocations.load();
  std::vector<double>* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2) << "operator new is not the counted one";
}

TEST(Allocation, NoneAFrameFromTheRecordingToTheJointAngle) {
  long estimates = 0;
  EXPECT_EQ(allocations_per_run({}, 2000, 20000, estimates), 0) << "over 20,000 unit frames, per-frame estimates";
}

TEST(Allocation, NoneAFrameThroughTheCausalMotionFilter) {
  tracking::SmoothingOptions causal;
  causal.mode = tracking::Smoothing::kCausal;
  causal.motion_noise = tracking::kHumanMotionNoise;
  long estimates = 0;
  EXPECT_EQ(allocations_per_run(causal, 2000, 20000, estimates), 0) << "over 20,000 unit frames, causal filter";
}

TEST(Allocation, NoneABatchOnSeveralThreads) {
  // Replay on several threads, on all of them: from the end of its fifth
  // batch (each of the kSlots batches' storage has grown to what a batch
  // needs) to the end of its thirteenth, each end told by progress.
  const Session& k = knee();
  RawRecordingReader reader(k.dir + "/session.csv", &k.rig);
  const calibration::FrameCorrector correct(k.rig, &k.cal);
  long estimates = 0;
  pipeline::TrackingStage stage(k.rig, &k.cal, tracking::Method::kJoint, {},
                                [&](const Joint&, double, const tracking::JointEstimate&) { ++estimates; });
  static_assert(pipeline::BatchTracking::kSlots < 5);
  long batches = 0, at_fifth = 0, at_13th = 0, estimates_between = 0;
  pipeline::BatchTracking(reader, correct, k.rig, stage).run(3, [&](double) {
    ++batches;
    if (batches == 5) at_fifth = g_allocations.load(), estimates_between = -estimates;
    if (batches == 13) at_13th = g_allocations.load(), estimates_between += estimates;
  });
  ASSERT_GE(batches, 13) << "the recording is too short";
  EXPECT_GT(estimates_between, 4 * static_cast<long>(pipeline::BatchTracking::kBatch) - 10)
      << "the batches gave no estimates";
  EXPECT_EQ(at_13th - at_fifth, 0) << "over eight batches of 2,048 unit frames, three threads";
}

}  // namespace
}  // namespace magdot
