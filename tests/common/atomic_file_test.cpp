#include "common/atomic_file.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "common/error.h"
#include "support/test_support.h"

namespace magdot {
namespace {

namespace fs = std::filesystem;

// Names in `dir` other than `keep`: a temporary left behind would show here.
std::vector<std::string> others(const std::string& dir, const std::string& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != keep) out.push_back(e.path().filename().string());
  return out;
}

TEST(AtomicFile, AppearsWholeAtCommit) {
  const std::string dir = test::scratch_dir("atomic_commit"), path = dir + "/out.csv";
  test::write_file(path, "old\n");
  {
    AtomicFile f(path);
    f.write("new\n");
    EXPECT_EQ(test::read_file(path), "old\n");  // not yet
    f.commit();
  }
  EXPECT_EQ(test::read_file(path), "new\n");
  EXPECT_TRUE(others(dir, "out.csv").empty());
  const auto perms = fs::status(path).permissions();
  EXPECT_NE(perms & fs::perms::others_read, fs::perms::none);  // the usual mode, not mkstemp's 0600
}

TEST(AtomicFile, AnErrorBeforeTheCommitLeavesTheOldFile) {
  const std::string dir = test::scratch_dir("atomic_error"), path = dir + "/cal.yaml";
  test::write_file(path, "version: 1\n");
  try {
    AtomicFile f(path);
    f.write("half");
    throw std::runtime_error("bad input half-way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(test::read_file(path), "version: 1\n");
  EXPECT_TRUE(others(dir, "cal.yaml").empty());
}

// What is not a regular file is written, not replaced: `--out /dev/null`
// must leave /dev/null a device. Shown on a pipe of the test's own.
TEST(AtomicFile, WritesAPipeInPlace) {
  const std::string dir = test::scratch_dir("atomic_pipe"), path = dir + "/pipe";
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  const int reader = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  {
    AtomicFile f(path);
    f.write("through\n");
    f.commit();
  }
  EXPECT_TRUE(fs::is_fifo(path));
  char buf[16] = {};
  EXPECT_EQ(::read(reader, buf, sizeof buf), 8);
  EXPECT_STREQ(buf, "through\n");
  ::close(reader);
}

// A symbolic link stays a link; the file it names gets the output.
TEST(AtomicFile, ReplacesTheFileALinkNames) {
  const std::string dir = test::scratch_dir("atomic_link");
  test::write_file(dir + "/real.csv", "old\n");
  fs::create_symlink("real.csv", dir + "/link.csv");
  {
    AtomicFile f(dir + "/link.csv");
    f.write("new\n");
    f.commit();
  }
  EXPECT_TRUE(fs::is_symlink(dir + "/link.csv"));
  EXPECT_EQ(test::read_file(dir + "/real.csv"), "new\n");
}

TEST(AtomicFile, RefusesADirectoryAndAMissingDirectoryByName) {
  const std::string dir = test::scratch_dir("atomic_dir");
  EXPECT_NE(test::error_of([&] { AtomicFile f(dir); }).find(dir + ": cannot write: is a directory"),
            std::string::npos);
  const std::string missing = dir + "/no/such/out.csv";
  EXPECT_NE(test::error_of([&] { AtomicFile f(missing); }).find(missing + ": cannot write: No such file"),
            std::string::npos);
}

// A full disk, as a file-size limit: the write fails (EFBIG), is reported
// with its reason, and the old file stays. In a child, whose limit ends
// with it.
TEST(AtomicFile, AFullDiskLeavesTheOldFile) {
  const std::string dir = test::scratch_dir("atomic_full"), path = dir + "/cal.yaml";
  const std::string old(10000, 'o');
  test::write_file(path, old);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      AtomicFile f(path);
      f.write(std::string(100000, 'n'));
      f.commit();
    } catch (const Error& e) {
      const std::string m = e.what();
      ::_exit(m.find("write failed: File too large") != std::string::npos ? 0 : 2);
    }
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(test::read_file(path), old);
  EXPECT_TRUE(others(dir, "cal.yaml").empty());
}

}  // namespace
}  // namespace magdot
