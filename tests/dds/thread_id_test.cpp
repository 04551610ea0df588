// The process's syscall(SYS_gettid) (dds/thread_id.h): every thread gets
// its own id, a forked child its new one, the middleware's library calls
// this copy, and every other system call goes to the C library as before.
#include "dds/thread_id.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace magdot::dds {
namespace {

TEST(ThreadId, EachThreadGetsItsOwnId) {
  cache_thread_ids();
  EXPECT_EQ(::syscall(SYS_gettid), ::gettid());
  EXPECT_EQ(::syscall(SYS_gettid), ::syscall(SYS_gettid));  // the copy, asked again
  constexpr int kThreads = 4;
  std::vector<long> cached(kThreads), real(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      cached[i] = ::syscall(SYS_gettid);
      real[i] = ::gettid();
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(cached, real);
  std::set<long> ids(cached.begin(), cached.end());
  ids.insert(::gettid());
  EXPECT_EQ(ids.size(), static_cast<size_t>(kThreads + 1));
}

// With no Node made first (each test is a process of its own under ctest):
// the first copy registers the fork handler.
TEST(ThreadId, AForkedChildGetsItsNewId) {
  const long parent = ::syscall(SYS_gettid);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child's one thread: its id is its process id, not the parent's.
    const long id = ::syscall(SYS_gettid);
    ::_exit(id == ::getpid() && id != parent ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(::syscall(SYS_gettid), parent);
}

TEST(ThreadId, OtherCallsGoToTheCLibrary) {
  EXPECT_EQ(::syscall(SYS_getpid), ::getpid());
  errno = 0;
  EXPECT_EQ(::syscall(SYS_close, -1), -1);
  EXPECT_EQ(errno, EBADF);
  // Four arguments come through: two bytes read at an offset.
  char path[] = "/tmp/magdot_thread_id_XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, "abcdef", 6), 6);
  char two[2] = {0, 0};
  EXPECT_EQ(::syscall(SYS_pread64, fd, two, 2, 3L), 2);
  EXPECT_EQ(std::string(two, 2), "de");
  ::close(fd);
  ::unlink(path);
}

// What the dynamic linker binds every library's syscall() to, Fast DDS's
// included: this process's copy, not the C library's.
TEST(ThreadId, TheLibrariesCallThisCopy) {
  void* bound = ::dlsym(RTLD_DEFAULT, "syscall");
  void* libc = ::dlsym(RTLD_NEXT, "syscall");
  ASSERT_NE(bound, nullptr);
  ASSERT_NE(libc, nullptr);
  EXPECT_NE(bound, libc);
  EXPECT_EQ(bound, reinterpret_cast<void*>(&::syscall));
}

}  // namespace
}  // namespace magdot::dds
