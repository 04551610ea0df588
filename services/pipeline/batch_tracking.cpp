#include "pipeline/batch_tracking.h"

#include <thread>

namespace magdot::pipeline {

BatchTracking::BatchTracking(FrameSource& source, const calibration::FrameCorrector& corrector, const Rig& rig,
                             TrackingStage& stage)
    : source_(source),
      corrector_(corrector),
      rig_(rig),
      stage_(stage),
      slots_(kSlots),
      joint_next_(rig.joints.size(), 0),
      joint_busy_(rig.joints.size(), false) {
  for (Slot& s : slots_) {
    s.frames.resize(kBatch);
    s.weighted.resize(kBatch);
    s.held.resize(rig.joints.size());
  }
}

BatchTracking::Task BatchTracking::next_task(bool sender) const {
  // The oldest batch first: sending it frees its slot for the next read,
  // and the read is the one task no two threads can share.
  if (sender && sent_ < read_) {
    bool tracked = true;
    for (size_t next : joint_next_) tracked = tracked && next > sent_;
    if (tracked) return {Task::kSend, sent_, 0};
  }
  if (!reading_ && !ended_ && read_ - sent_ < kSlots) return {Task::kRead, read_, 0};
  Task best;
  for (size_t j = 0; j < joint_next_.size(); ++j)
    if (!joint_busy_[j] && joint_next_[j] < read_ && (best.kind == Task::kNone || joint_next_[j] < best.batch))
      best = {Task::kTrack, joint_next_[j], j};
  return best;
}

void BatchTracking::perform(const Task& t, const std::function<void(double)>& progress) {
  Slot& slot = slots_[t.batch % kSlots];
  switch (t.kind) {
    case Task::kRead: {
      size_t n = 0;
      for (; n < kBatch && source_.next(slot.frames[n]); ++n) {
        corrector_.apply(slot.frames[n]);
        if (const Unit* u = rig_.find_unit(slot.frames[n].unit))
          tracking::weigh_readings(*u, slot.frames[n], slot.weighted[n]);
      }
      slot.size = n;
      slot.progress = source_.progress();
      break;
    }
    case Task::kTrack:
      stage_.feed(t.joint, slot.frames.data(), slot.weighted.data(), slot.size, slot.held[t.joint]);
      break;
    case Task::kSend:
      stage_.send(slot.held, slot.size);
      if (progress) progress(slot.progress);
      break;
    case Task::kNone:
      break;
  }
}

void BatchTracking::done(const Task& t) {
  switch (t.kind) {
    case Task::kRead:
      reading_ = false;
      ++read_;
      ended_ = slots_[t.batch % kSlots].size < kBatch;
      break;
    case Task::kTrack:
      joint_busy_[t.joint] = false;
      ++joint_next_[t.joint];
      break;
    case Task::kSend:
      ++sent_;
      stop_ = ended_ && sent_ == read_;
      break;
    case Task::kNone:
      break;
  }
}

void BatchTracking::work(bool sender, const std::function<void(double)>& progress) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    const Task t = next_task(sender);
    if (t.kind == Task::kNone) {
      changed_.wait(lock);
      continue;
    }
    if (t.kind == Task::kRead) reading_ = true;
    if (t.kind == Task::kTrack) joint_busy_[t.joint] = true;
    lock.unlock();
    try {
      perform(t, progress);
    } catch (...) {
      lock.lock();
      if (!error_) error_ = std::current_exception();
      stop_ = true;
      changed_.notify_all();
      return;
    }
    lock.lock();
    done(t);
    changed_.notify_all();
  }
}

void BatchTracking::run(size_t threads, const std::function<void(double)>& progress) {
  std::vector<std::thread> helpers;
  try {
    for (size_t i = 1; i < threads; ++i) helpers.emplace_back([this] { work(false, {}); });
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
    stop_ = true;
    changed_.notify_all();
  }
  work(true, progress);
  for (auto& h : helpers) h.join();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace magdot::pipeline
