// A full disk while an output is written (engine/atomic_file.h): one error
// naming the file, the previous file intact and no temporary left. Without
// root a full disk is stood in for by RLIMIT_FSIZE in a child process with
// SIGXFSZ ignored (writes past the limit fail with EFBIG, as ENOSPC would);
// as root, a 1 MB tmpfs is filled for real.
#include "engine/atomic_file.h"

#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/checkpoint_file.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

/// Runs `write` in a child whose files may not grow past `limit` bytes, and
/// returns the message of the Status it gave ("" when it succeeded, "child
/// failed" when the child did not report).
std::string messageUnderFileSizeLimit(rlim_t limit, const std::function<Status()>& write) {
  int pipeFds[2];
  if (::pipe(pipeFds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipeFds[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit r{limit, limit};
    if (::setrlimit(RLIMIT_FSIZE, &r) != 0) ::_exit(2);
    const Status s = write();
    const std::string message = s.ok() ? std::string() : s.message();
    if (::write(pipeFds[1], message.data(), message.size()) != ssize_t(message.size())) ::_exit(3);
    ::_exit(0);
  }
  ::close(pipeFds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipeFds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, std::size_t(n));
  ::close(pipeFds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "child failed";
  return message;
}

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("penumbra-full-disk-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FullDisk, AFailedWriteNamesTheFileAndKeepsThePreviousOne) {
  const fs::path target = dir_ / "patches.csv";
  ASSERT_TRUE(writeTextAtomically(target, "the previous content\n").ok());
  // 100 kB fails in fwrite itself; 3 kB sits in stdio's buffer until fclose flushes it.
  for (std::size_t size : {std::size_t(100000), std::size_t(3000)}) {
    const std::string message =
        messageUnderFileSizeLimit(1000, [&] { return writeTextAtomically(target, std::string(size, 'x')); });
    EXPECT_NE(message.find("cannot write '" + target.string() + "'"), std::string::npos) << size << ": " << message;
    EXPECT_NE(message.find("File too large"), std::string::npos) << size << ": " << message;
    EXPECT_EQ(slurp(target), "the previous content\n") << size;
    EXPECT_EQ(filesIn(dir_), std::vector<std::string>{"patches.csv"}) << "a temporary was left, " << size;
  }
  // Under the limit the same write goes through: the limit is what failed.
  EXPECT_EQ(messageUnderFileSizeLimit(1000, [&] { return writeTextAtomically(target, std::string(900, 'y')); }), "");
  EXPECT_EQ(slurp(target), std::string(900, 'y'));
}

TEST_F(FullDisk, ACheckpointIsWrittenWholeOrNotAtAll) {
  const fs::path target = dir_ / "out.csv.penumbra-checkpoint";
  CheckpointFile small;
  small.fields = {{"step", "1"}};
  small.payload.assign(100, 1);
  ASSERT_TRUE(writeCheckpointFile(target, "test", 1, small).ok());
  const std::string previous = slurp(target);
  CheckpointFile large = small;
  large.payload.assign(50000, 2);
  const std::string message = messageUnderFileSizeLimit(4096, [&] { return writeCheckpointFile(target, "test", 1, large); });
  EXPECT_NE(message.find("cannot write '" + target.string() + "'"), std::string::npos) << message;
  EXPECT_EQ(slurp(target), previous);
  EXPECT_TRUE(readCheckpointFile(target, "test", 1, "fix").ok());
  EXPECT_EQ(filesIn(dir_), std::vector<std::string>{target.filename().string()});
}

/// A real full disk: a 1 MB tmpfs, which needs root and a working mount.
TEST_F(FullDisk, OnAOneMegabyteTmpfs) {
  if (::geteuid() != 0)
    GTEST_SKIP() << "not root, so no tmpfs can be mounted; FullDisk.AFailedWriteNamesTheFileAndKeepsThePreviousOne "
                    "covers the error path with RLIMIT_FSIZE";
  const fs::path mountPoint = dir_ / "tmpfs";
  fs::create_directories(mountPoint);
  if (::mount("tmpfs", mountPoint.c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "mounting a 1 MB tmpfs failed (" << std::strerror(errno)
                 << "; a container without CAP_SYS_ADMIN?); the RLIMIT_FSIZE test covers the error path";
  const fs::path target = mountPoint / "image.pfm";
  const Status old = writeTextAtomically(target, "the previous image");
  const Status full = writeTextAtomically(target, std::string(2 << 20, 'x'));
  const std::string content = slurp(target);
  const std::vector<std::string> files = filesIn(mountPoint);
  ::umount(mountPoint.c_str());
  ASSERT_TRUE(old.ok()) << old.message();
  ASSERT_FALSE(full.ok());
  EXPECT_NE(full.message().find("cannot write '" + target.string() + "'"), std::string::npos) << full.message();
  EXPECT_NE(full.message().find("No space left on device"), std::string::npos) << full.message();
  EXPECT_EQ(content, "the previous image");
  EXPECT_EQ(files, std::vector<std::string>{"image.pfm"});
}

}  // namespace
}  // namespace penumbra
