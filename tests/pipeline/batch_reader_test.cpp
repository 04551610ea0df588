// BatchReader: every frame of the source, in order, in batches, each
// frame calibrated and weighed; what the source throws reaches the
// consumer; a consumer that stops early does not leave the reader behind.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "common/error.h"
#include "pipeline/batch_reader.h"
#include "support/test_support.h"

namespace magdot::pipeline {
namespace {

// `count` frames of the elbow's units in turn (none: without end), 20 ms
// apart; after `throw_after` frames, a bad line.
class CountingSource : public FrameSource {
 public:
  CountingSource(const Rig& rig, long count, long throw_after = -1)
      : rig_(rig), count_(count), throw_after_(throw_after) {}
  bool next(UnitFrame& f) override {
    if (count_ >= 0 && given_ == count_) return false;
    if (given_ == throw_after_) fail("frames.csv", given_ + 2, "bx_uT", "not a number");
    const Unit& u = rig_.units[static_cast<size_t>(given_) % rig_.units.size()];
    f.unit = u.id;
    f.t_s = 0.02 * static_cast<double>(given_ / static_cast<long>(rig_.units.size()));
    f.line = given_ + 2;
    f.readings.resize(u.sensors_mm.size());
    for (size_t i = 0; i < f.readings.size(); ++i) {
      f.readings[i].sensor = static_cast<int>(i);
      f.readings[i].b_uT = Eigen::Vector3d(20.0 + static_cast<double>(i), 5.0, -40.0);
      f.readings[i].temp_C = 30.0;
    }
    ++given_;
    return true;
  }
  double progress() const override { return count_ > 0 ? static_cast<double>(given_) / count_ : 0.0; }

 private:
  const Rig& rig_;
  long count_, throw_after_, given_ = 0;
};

const Rig& elbow() {
  static const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  return rig;
}

TEST(BatchReader, GivesEveryFrameInOrderCalibratedAndWeighed) {
  const calibration::FrameCorrector corrector(elbow(), nullptr);
  CountingSource source(elbow(), 5000);
  BatchReader reader(source, corrector, elbow());
  std::vector<size_t> sizes;
  long seen = 0;
  for (bool last = false; !last;) {
    const BatchReader::Batch& b = reader.next();
    sizes.push_back(b.frames.size());
    ASSERT_EQ(b.weighted.size(), b.frames.size());
    for (size_t i = 0; i < b.frames.size(); ++i, ++seen) {
      EXPECT_EQ(b.frames[i].line, seen + 2);
      EXPECT_GT(b.frames[i].readings[0].sigma_uT, 0.0) << "calibrated: the noise σ is set";
      EXPECT_EQ(b.weighted[i].size(), b.frames[i].readings.size());
    }
    last = b.last;
    reader.release();
  }
  EXPECT_EQ(sizes, (std::vector<size_t>{BatchReader::kBatch, BatchReader::kBatch, 5000 - 2 * BatchReader::kBatch}));
  EXPECT_EQ(seen, 5000);
}

TEST(BatchReader, WhatTheSourceThrowsReachesTheConsumer) {
  const calibration::FrameCorrector corrector(elbow(), nullptr);
  CountingSource source(elbow(), -1, 3000);
  BatchReader reader(source, corrector, elbow());
  EXPECT_FALSE(reader.next().last);  // the first 2,048 frames were good
  reader.release();
  EXPECT_EQ(test::error_of([&] { reader.next(); }), "frames.csv:3002: bx_uT: not a number");
}

TEST(BatchReader, AConsumerThatStopsEarlyStopsTheReader) {
  // On a thread of its own, so a reader left behind fails the test rather
  // than hanging it (what it uses lives to the end of the process).
  static const calibration::FrameCorrector corrector(elbow(), nullptr);
  static CountingSource source(elbow(), -1);  // without end
  std::promise<void> stopped;
  std::future<void> done = stopped.get_future();
  std::thread([p = std::move(stopped)]() mutable {
    {
      BatchReader reader(source, corrector, elbow());
      reader.next();  // the reader fills the other batch, then waits for this one
    }
    p.set_value();
  }).detach();
  EXPECT_EQ(done.wait_for(std::chrono::seconds(30)), std::future_status::ready);
}

}  // namespace
}  // namespace magdot::pipeline
