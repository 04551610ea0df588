#pragma once
// A fixed set of worker threads that run one task on every worker at once
// and return when all are done: the fork-join of `magdot replay --threads`,
// where each worker takes its share of the joints of a batch of frames.
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace magdot {

class WorkerPool {
 public:
  // `threads` workers in all, the calling thread being one of them.
  explicit WorkerPool(size_t threads) : size_(std::max<size_t>(1, threads)) {
    for (size_t w = 1; w < size_; ++w) threads_.emplace_back([this, w] { work(w); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& t : threads_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  size_t size() const { return size_; }

  // Runs task(worker) for worker = 0 … size() − 1, worker 0 on this thread;
  // returns when all have returned, rethrowing the first exception. The
  // task is called where it is, never copied (no allocation a run).
  template <typename Task>
  void run(Task&& task) {
    using T = std::remove_reference_t<Task>;
    run_erased(const_cast<void*>(static_cast<const void*>(&task)),
               [](void* t, size_t w) { (*static_cast<T*>(t))(w); });
  }

 private:
  void run_erased(void* task, void (*call)(void*, size_t)) {
    {
      std::lock_guard<std::mutex> lock(m_);
      task_ = task;
      call_ = call;
      pending_ = size_ - 1;
      error_ = nullptr;
      ++generation_;
    }
    start_.notify_all();
    run_one(0);
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [this] { return pending_ == 0; });
    task_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

  void run_one(size_t w) {
    try {
      call_(task_, w);
    } catch (...) {
      std::lock_guard<std::mutex> lock(m_);
      if (!error_) error_ = std::current_exception();
    }
  }

  void work(size_t w) {
    size_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      run_one(w);
      std::lock_guard<std::mutex> lock(m_);
      if (--pending_ == 0) done_.notify_one();
    }
  }

  size_t size_;
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable start_, done_;
  void* task_ = nullptr;
  void (*call_)(void*, size_t) = nullptr;
  size_t pending_ = 0, generation_ = 0;
  std::exception_ptr error_;
  bool stop_ = false;
};

}  // namespace magdot
