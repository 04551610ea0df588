#pragma once
// An output file that appears whole or not at all: written to a temporary
// file beside it, flushed and fsync'ed, then renamed over the path. Until
// commit() the old file (if any) is untouched; destroyed without a commit
// (an error, a signal that unwinds), the temporary is removed. So a tool
// may read X and write X (`--cal X --out X`), and a full disk or a bad
// input half-way leaves what was there. A symbolic link stays and the file
// it names is replaced. The path "-" is standard output, and a path that is
// not a regular file (a device such as /dev/null, a pipe) is that file:
// both are written as the output comes.
#include <cstdio>
#include <string>
#include <string_view>

namespace magdot {

class AtomicFile {
 public:
  // Throws Error naming the path when the temporary cannot be created (a
  // missing directory, no permission, the path is a directory).
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Throws Error naming the path and the system's reason on a failed write.
  void write(std::string_view bytes);
  // Flushes standard output as it goes (a live stream is read as it comes).
  bool is_stdout() const { return f_ == stdout; }
  // Flushes, syncs and renames into place; throws Error naming the path and
  // the reason when any step fails (the old file then stays).
  void commit();
  const std::string& path() const { return path_; }

 private:
  void discard();
  std::string path_, target_, temp_;  // temp_: empty once renamed, or when written in place
  std::FILE* f_ = nullptr;
};

// Writes `text` to `path` atomically.
void write_file_atomically(const std::string& path, std::string_view text);

}  // namespace magdot
