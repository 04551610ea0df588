#pragma once
// Fast DDS 2.9 as Debian builds it (without NDEBUG) checks, on every call
// into a reader's WriterProxy, that the caller holds the reader's lock,
// against syscall(SYS_gettid): about eight times a received sample, 80,000
// system calls a second for the body at 200 Hz, each one an exit to the
// hypervisor on a virtual machine. This process's syscall(SYS_gettid) is
// answered from a per-thread copy instead (kept right across fork()); every
// other syscall() goes to the C library's as before.
namespace magdot::dds {

// Registers the fork handler that renews the copies (every Node calls it,
// which also links the copy into every program with a participant; the
// first copy made registers it too).
void cache_thread_ids();

}  // namespace magdot::dds
