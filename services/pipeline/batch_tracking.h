#pragma once
// The tracking of `magdot replay --threads N`: a recording's frames read,
// calibrated and weighed in batches, each batch's joints tracked through it,
// and the estimates sent in the order one thread gives them — each a task
// the next free thread takes. A joint's solves are a chain in time (each
// starts from the last), the joints are apart: so a joint goes on into the
// next batch as soon as it is through this one, and no thread waits at a
// batch's end for another's last joint, nor is there a reading thread beside
// the workers. Up to kSlots batches are in hand at once; their storage is
// kept from turn to turn.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <vector>

#include "calibration/frame_corrector.h"
#include "common/recording.h"
#include "common/rig.h"
#include "pipeline/pipeline.h"
#include "tracking/weighted_reading.h"

namespace magdot::pipeline {

class BatchTracking {
 public:
  // Frames a batch holds: long enough that a task costs far more than
  // taking it, short enough that kSlots batches take a few megabytes.
  static constexpr size_t kBatch = 2048;
  static constexpr size_t kSlots = 4;

  // `source`, `corrector` and `stage` (whose rig is `rig`) outlive it.
  BatchTracking(FrameSource& source, const calibration::FrameCorrector& corrector, const Rig& rig,
                TrackingStage& stage);
  BatchTracking(const BatchTracking&) = delete;
  BatchTracking& operator=(const BatchTracking&) = delete;

  // Once: tracks every frame of the source on `threads` threads, this one among
  // them; the stage's sink and `progress` (the source's, after each batch)
  // are called on this thread alone. Returns once every estimate is sent;
  // what a task threw (the source's error, the sink's) is thrown here once
  // every thread has stopped. The stage's finish() is the caller's.
  void run(size_t threads, const std::function<void(double)>& progress);

 private:
  struct Slot {
    std::vector<UnitFrame> frames;  // calibrated
    std::vector<std::vector<tracking::WeightedReading>> weighted;  // of each frame (tracking::weigh_readings)
    size_t size = 0;                // frames read into it
    double progress = 0;            // of the source, once read
    std::vector<TrackingStage::Held> held;  // each joint's estimates of the batch
  };
  // What a thread does next; `batch` counts from the source's start.
  struct Task {
    enum Kind { kNone, kRead, kTrack, kSend } kind = kNone;
    size_t batch = 0, joint = 0;
  };

  Task next_task(bool sender) const;
  void perform(const Task& t, const std::function<void(double)>& progress);
  void done(const Task& t);
  void work(bool sender, const std::function<void(double)>& progress);

  FrameSource& source_;
  const calibration::FrameCorrector& corrector_;
  const Rig& rig_;
  TrackingStage& stage_;
  std::vector<Slot> slots_;
  // Guarded by mutex_: batches read (the last shorter than kBatch), whether
  // one is being read, each joint's next batch and whether a thread has it,
  // batches sent.
  std::mutex mutex_;
  std::condition_variable changed_;
  size_t read_ = 0, sent_ = 0;
  bool reading_ = false, ended_ = false, stop_ = false;
  std::vector<size_t> joint_next_;
  std::vector<bool> joint_busy_;
  std::exception_ptr error_;
};

}  // namespace magdot::pipeline
