#include "engine/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace penumbra {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("penumbra-atomic-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }

  std::vector<std::string> filesInDir() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    return names;
  }

  fs::path dir_;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(AtomicFile, WritesTextWhole) {
  const fs::path target = dir_ / "report.csv";
  ASSERT_TRUE(writeTextAtomically(target, "iteration,residual\n0,1\n").ok());
  EXPECT_EQ(slurp(target), "iteration,residual\n0,1\n");
  EXPECT_EQ(filesInDir(), std::vector<std::string>{"report.csv"});
}

TEST_F(AtomicFile, ReplacesAnExistingFile) {
  const fs::path target = dir_ / "stats.json";
  ASSERT_TRUE(writeTextAtomically(target, "a much longer old content").ok());
  ASSERT_TRUE(writeTextAtomically(target, "new").ok());
  EXPECT_EQ(slurp(target), "new");
}

TEST_F(AtomicFile, EmptyTextGivesAnEmptyFile) {
  const fs::path target = dir_ / "empty.txt";
  ASSERT_TRUE(writeTextAtomically(target, "").ok());
  EXPECT_TRUE(fs::exists(target));
  EXPECT_EQ(fs::file_size(target), 0u);
}

TEST_F(AtomicFile, TemporaryIsBesideTheTargetAndDistinct) {
  const fs::path target = dir_ / "out.exr";
  fs::path seen;
  ASSERT_TRUE(writeFileAtomically(target, [&](const fs::path& temp) -> Status {
                seen = temp;
                std::ofstream(temp) << "x";
                return {};
              }).ok());
  EXPECT_EQ(seen.parent_path(), dir_);
  EXPECT_NE(seen, target);
  EXPECT_EQ(seen.extension(), ".exr");  // tools that look at the name still see the format
  EXPECT_FALSE(fs::exists(seen));
  EXPECT_EQ(slurp(target), "x");
}

TEST_F(AtomicFile, FailingWriterLeavesTheOldFileAndNoTemporary) {
  const fs::path target = dir_ / "out.csv";
  ASSERT_TRUE(writeTextAtomically(target, "old").ok());
  const Status s = writeFileAtomically(target, [](const fs::path& temp) -> Status {
    std::ofstream(temp) << "half of the new cont";
    return Error{"disk full"};
  });
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "cannot write '" + target.string() + "': disk full");
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(filesInDir(), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFile, ThrowingWriterBecomesAnError) {
  const fs::path target = dir_ / "out.csv";
  const Status s = writeFileAtomically(target, [](const fs::path& temp) -> Status {
    std::ofstream(temp) << "partial";
    throw std::runtime_error("writer broke");
  });
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("writer broke"), std::string::npos) << s.message();
  EXPECT_TRUE(filesInDir().empty());
}

TEST_F(AtomicFile, MissingFolderIsNamed) {
  const fs::path target = dir_ / "missing" / "out.csv";
  const Status s = writeTextAtomically(target, "x");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("out.csv"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("folder '" + (dir_ / "missing").string() + "' does not exist"), std::string::npos)
      << s.message();
}

TEST_F(AtomicFile, FolderInTheWayIsAnError) {
  fs::create_directory(dir_ / "out.csv");
  const Status s = writeTextAtomically(dir_ / "out.csv", "x");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("folder of that name"), std::string::npos) << s.message();
  EXPECT_TRUE(fs::is_directory(dir_ / "out.csv"));
}

TEST_F(AtomicFile, ParentThatIsAFileIsAnError) {
  std::ofstream(dir_ / "plain") << "x";
  const Status s = writeTextAtomically(dir_ / "plain" / "out.csv", "x");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("is not a folder"), std::string::npos) << s.message();
}

TEST_F(AtomicFile, ReadOnlyFolderIsAnError) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root, which may write into any folder";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  const Status s = writeTextAtomically(dir_ / "out.csv", "x");
  fs::permissions(dir_, fs::perms::owner_all);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("not writable"), std::string::npos) << s.message();
  EXPECT_TRUE(filesInDir().empty());
}

TEST_F(AtomicFile, ConcurrentWritersLeaveOneWholeVersion) {
  const fs::path target = dir_ / "shared.txt";
  std::vector<std::string> versions;
  for (int i = 0; i < 8; ++i) versions.push_back(std::string(100000, char('a' + i)));
  std::vector<std::thread> writers;
  for (const std::string& v : versions) {
    writers.emplace_back([&target, &v] { EXPECT_TRUE(writeTextAtomically(target, v).ok()); });
  }
  for (std::thread& t : writers) t.join();
  const std::string result = slurp(target);
  EXPECT_NE(std::find(versions.begin(), versions.end(), result), versions.end()) << "a mixed or truncated file";
  EXPECT_EQ(filesInDir(), std::vector<std::string>{"shared.txt"});
}

}  // namespace
}  // namespace penumbra
