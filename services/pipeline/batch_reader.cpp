#include "pipeline/batch_reader.h"

namespace magdot::pipeline {

BatchReader::BatchReader(FrameSource& source, const calibration::FrameCorrector& corrector, const Rig& rig)
    : source_(source), corrector_(corrector), rig_(rig) {
  for (Slot& s : slots_) {
    s.batch.frames.resize(kBatch);
    s.batch.weighted.resize(kBatch);
  }
  reader_ = std::thread([this] { read(); });
}

BatchReader::~BatchReader() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  reader_.join();
}

void BatchReader::read() {
  try {
    for (size_t b = 0;; b ^= 1) {
      Slot& slot = slots_[b];
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return !slot.full || stop_; });
        if (stop_) return;
      }
      Batch& batch = slot.batch;
      // A short last batch was cut to its size: a batch after it never comes.
      size_t n = 0;
      for (; n < kBatch && source_.next(batch.frames[n]); ++n) {
        corrector_.apply(batch.frames[n]);
        if (const Unit* u = rig_.find_unit(batch.frames[n].unit))
          tracking::weigh_readings(*u, batch.frames[n], batch.weighted[n]);
      }
      if (n < kBatch) {
        batch.frames.resize(n);
        batch.weighted.resize(n);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      batch.progress = source_.progress();
      batch.last = n < kBatch;
      slot.full = true;
      changed_.notify_all();
      if (batch.last) return;
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
    changed_.notify_all();
  }
}

const BatchReader::Batch& BatchReader::next() {
  Slot& slot = slots_[at_];
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return slot.full || error_; });
  if (!slot.full) std::rethrow_exception(error_);
  return slot.batch;
}

void BatchReader::release() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[at_].full = false;
  }
  changed_.notify_all();
  at_ ^= 1;
}

}  // namespace magdot::pipeline
