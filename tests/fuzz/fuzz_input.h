#pragma once
// What the fuzz targets share. A target feeds one input to one parser and
// accepts exactly two outcomes: a parse, or magdot::Error (a named
// refusal). Any other exception escapes and aborts, which libFuzzer (and
// the corpus replay in the normal build) reports as a failure: an unnamed
// error is a bug, as a crash or a sanitizer report is.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "common/rig.h"

namespace magdot::fuzz {

// The input as a file the parsers open by name: an anonymous memory file,
// closed when this goes.
class MemoryFile {
 public:
  MemoryFile(const uint8_t* data, size_t size) : fd_(::memfd_create("fuzz-input", 0)) {
    if (fd_ < 0) throw std::runtime_error("memfd_create failed");
    for (size_t done = 0; done < size;) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) throw std::runtime_error("write to the memory file failed");
      done += static_cast<size_t>(n);
    }
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

inline std::string text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The shipped elbow rig, which the inputs that need a rig are read against.
inline const Rig& elbow_rig() {
  static const Rig rig = load_rig(std::string(MAGDOT_SOURCE_DIR) + "/config/rigs/elbow.yaml");
  return rig;
}

template <typename F>
void refused_or_parsed(F&& f) {
  try {
    f();
  } catch (const Error&) {
  }
}

}  // namespace magdot::fuzz
