// WorkerPool: a run calls its task once on every worker, on threads of
// their own, and returns when all are done; a worker's exception comes out
// of run(), and the pool runs on after it.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "common/worker_pool.h"

namespace magdot {
namespace {

TEST(WorkerPool, RunsTheTaskOnceOnEveryWorker) {
  WorkerPool pool(3);
  for (int round = 0; round < 50; ++round) {
    std::mutex m;
    std::multiset<size_t> workers;
    std::set<std::thread::id> threads;
    pool.run([&](size_t w) {
      std::lock_guard<std::mutex> lock(m);
      workers.insert(w);
      threads.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(workers, (std::multiset<size_t>{0, 1, 2})) << round;
    EXPECT_EQ(threads.size(), 3u);
    EXPECT_TRUE(threads.count(std::this_thread::get_id())) << "worker 0 is the caller";
  }
}

TEST(WorkerPool, AWorkersExceptionComesOutOfRun) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run([](size_t w) {
    if (w == 1) throw std::runtime_error("worker 1 failed");
  }), std::runtime_error);
  std::atomic<int> calls{0};
  pool.run([&](size_t) { ++calls; });
  EXPECT_EQ(calls, 2);
}

}  // namespace
}  // namespace magdot
