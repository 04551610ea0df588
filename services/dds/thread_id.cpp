#include "dds/thread_id.h"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <mutex>

namespace {

// Bumped in the child of a fork(): its one thread has a new id.
std::atomic<unsigned> g_generation{1};
thread_local long t_tid = 0;
thread_local unsigned t_generation = 0;

using SyscallFunction = long (*)(long, ...);

SyscallFunction libc_syscall() {
  static const auto f = reinterpret_cast<SyscallFunction>(::dlsym(RTLD_NEXT, "syscall"));
  return f;
}

}  // namespace

// Found before the C library's by every library of the process (the
// executable's symbols come first), Fast DDS's among them.
extern "C" long syscall(long number, ...) {
  if (number == SYS_gettid) {
    if (t_generation != g_generation.load(std::memory_order_relaxed)) {
      magdot::dds::cache_thread_ids();  // the fork handler first: no copy outlives a fork
      t_tid = ::gettid();               // the C library's wrapper: a system call of its own
      t_generation = g_generation.load(std::memory_order_relaxed);
    }
    return t_tid;
  }
  // The C library's syscall() takes up to six arguments and reads six.
  va_list ap;
  va_start(ap, number);
  long a[6];
  for (long& x : a) x = va_arg(ap, long);
  va_end(ap);
  const SyscallFunction f = libc_syscall();
  if (!f) {
    errno = ENOSYS;
    return -1;
  }
  return f(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace magdot::dds {

void cache_thread_ids() {
  static std::once_flag once;
  std::call_once(once, [] {
    ::pthread_atfork(nullptr, nullptr, [] { g_generation.fetch_add(1, std::memory_order_relaxed); });
  });
}

}  // namespace magdot::dds
