#include "common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "common/error.h"

namespace magdot {
namespace {

std::string reason() { return std::strerror(errno); }

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path == "-") {
    f_ = stdout;
    return;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // through symbolic links
  if (fs::is_directory(st)) fail(path, 0, "", "cannot write: is a directory");
  // Not a file (a device such as /dev/null, a pipe): written as it comes;
  // a rename would replace it.
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_) fail(path, 0, "", "cannot write: " + reason());
    return;
  }
  // A symbolic link keeps pointing where it did: the file it names is replaced.
  target_ = fs::is_symlink(fs::symlink_status(path, ec)) ? fs::weakly_canonical(path, ec).string() : path;
  if (target_.empty()) target_ = path;
  const fs::path p(target_);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::string templ = (dir / ("." + p.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) fail(path, 0, "", "cannot write: " + reason());
  // mkstemp makes it 0600; an output file gets the usual mode.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  temp_ = templ;
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(temp_.c_str());
    fail(path, 0, "", "cannot write: " + reason());
  }
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (!f_) return;
  if (f_ != stdout) std::fclose(f_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  f_ = nullptr;
}

void AtomicFile::write(std::string_view bytes) {
  if (!f_) fail(path_, 0, "", "internal: write after commit");
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) {
    const std::string why = reason();
    discard();
    fail(path_, 0, "", "write failed: " + why);
  }
  if (f_ == stdout) std::fflush(f_);
}

void AtomicFile::commit() {
  if (!f_) return;
  if (f_ == stdout || temp_.empty()) {  // written as it came
    const bool flushed = std::fflush(f_) == 0;
    const bool closed = f_ == stdout || std::fclose(f_) == 0;
    f_ = nullptr;
    if (!flushed || !closed) fail(path_, 0, "", "write failed: " + reason());
    return;
  }
  // Every step's failure (a full disk shows at the flush or the sync)
  // leaves the old file and removes the temporary.
  if (std::fflush(f_) != 0 || ::fsync(::fileno(f_)) != 0) {
    const std::string why = reason();
    discard();
    fail(path_, 0, "", "write failed: " + why);
  }
  const int closed = std::fclose(f_);
  f_ = nullptr;
  if (closed != 0 || std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const std::string why = reason();
    ::unlink(temp_.c_str());
    temp_.clear();
    fail(path_, 0, "", "write failed: " + why);
  }
  temp_.clear();
  // The rename itself is durable once the directory is synced.
  const std::filesystem::path p(target_);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomically(const std::string& path, std::string_view text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

}  // namespace magdot
