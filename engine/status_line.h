#pragma once
// Progress of work whose end is not known in advance, such as an iterative
// solve that stops when its residual is small enough: a label and a free-text
// status the work rewrites as it goes, with the time taken, on a terminal's
// transient line (engine/terminal_line.h). Progress (engine/progress.h) is the
// bar for work with a known total. Quiet when stderr is not a terminal.
#include <chrono>
#include <mutex>
#include <string>
#include <string_view>

namespace penumbra {

/// "solve  iteration 37, residual 3.2e-05 -> 1e-04  0:12", or with `final`
/// "solve  iteration 52, residual 8.1e-05 -> 1e-04  done in 3.4 s".
std::string formatStatusLine(std::string_view label, std::string_view status, double elapsedSeconds, bool final);

class StatusLine {
 public:
  /// `enabled` false forces quiet; true still draws only on a terminal.
  explicit StatusLine(std::string label, bool enabled = true);
  ~StatusLine();
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  /// The status now; drawn at most ten times a second. Safe from any thread.
  void update(std::string status);
  /// Draws the last status with the time taken and ends the line; nothing
  /// when no status was given.
  void finish();

 private:
  std::string label_, status_;
  bool enabled_;
  bool drawn_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
  std::mutex mutex_;
};

}  // namespace penumbra
