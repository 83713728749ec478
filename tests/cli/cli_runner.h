#pragma once
// Runs the built `penumbra` program the way a user's shell would and
// captures its exit status and output, for end-to-end tests.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace penumbra::test {

struct CliResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};

inline CliResult runCli(const std::string& arguments) {
  const std::string command = std::string(PENUMBRA_CLI) + " " + arguments + " 2>&1";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), int(buffer.size()), pipe)) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// A fresh folder under the system temp directory, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("penumbra-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& leaf) const { return path_ / leaf; }

 private:
  std::filesystem::path path_;
};

inline std::string sourcePath(const std::string& relative) { return std::string(PENUMBRA_SOURCE_DIR) + "/" + relative; }

/// A file's bytes, for comparing outputs bit for bit ("" when it cannot be read).
inline std::string readBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The program started in the background, its output going to `log`, for
/// tests that signal it while it works. Returns the child's pid.
inline pid_t startCli(const std::string& arguments, const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string command = "exec " + std::string(PENUMBRA_CLI) + " " + arguments + " > '" + log.string() + "' 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// The exit status of a child started by startCli; -signal when a signal ended it.
inline int waitForCli(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace penumbra::test
