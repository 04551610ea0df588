#pragma once
// A recording's frames read, calibrated and weighed in batches on a thread
// of their own, one batch ahead of the consumer that tracks them (replay on
// several threads). Two batches take turns: while the consumer has one, the
// reader fills the other. A batch's frames and weights keep their storage
// from turn to turn.
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "calibration/frame_corrector.h"
#include "common/recording.h"
#include "common/rig.h"
#include "tracking/localizer.h"

namespace magdot::pipeline {

class BatchReader {
 public:
  // Frames a batch holds: long enough that tracking a batch on several
  // threads costs little in its fork and join, short enough that its
  // frames take well under a megabyte.
  static constexpr size_t kBatch = 2048;
  struct Batch {
    std::vector<UnitFrame> frames;  // calibrated
    std::vector<std::vector<tracking::WeightedReading>> weighted;  // of each frame (tracking::weigh_readings)
    double progress = 0;  // of the source, once the batch was read
    bool last = false;    // the source ended with it
  };

  // Starts reading at once; `source`, `corrector` and `rig` outlive it.
  BatchReader(FrameSource& source, const calibration::FrameCorrector& corrector, const Rig& rig);
  // Stops the reader wherever it is, and joins it.
  ~BatchReader();
  BatchReader(const BatchReader&) = delete;
  BatchReader& operator=(const BatchReader&) = delete;

  // The next batch, once read; what the source threw is thrown here. It
  // stays the caller's until release().
  const Batch& next();
  void release();

 private:
  struct Slot {
    Batch batch;
    bool full = false;
  };
  void read();

  FrameSource& source_;
  const calibration::FrameCorrector& corrector_;
  const Rig& rig_;
  Slot slots_[2];
  size_t at_ = 0;  // the consumer's slot
  std::mutex mutex_;
  std::condition_variable changed_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread reader_;  // last: started once the rest is in place
};

}  // namespace magdot::pipeline
