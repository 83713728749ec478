#pragma once
// Progress of long work: a bar with percent, rate and time left on a
// terminal (stderr), nothing at all when stderr is not a terminal. Safe to
// advance from many threads; redraws at most ten times a second, on the
// terminal's transient line (engine/terminal_line.h), so that messages
// logged meanwhile are not written into the bar.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace penumbra {

/// "0:03", "12:40", "1:02:03": times left and taken, as progress displays show them.
std::string clockTime(double seconds);
/// "done in 12.3 s", or "done in 1:02:05" past a minute.
std::string doneIn(double seconds);

/// The bar's text, "render  [#######.....]  62%  1520 tiles/s  ETA 0:03",
/// or with `final` "render  [############]  100%  1520 tiles/s  done in 12.3 s".
std::string formatProgressLine(std::string_view label, std::uint64_t done, std::uint64_t total, std::string_view unit,
                               double elapsedSeconds, bool final);

class Progress {
 public:
  /// `unit` names what is counted ("tiles", "rows"); `enabled` false forces quiet.
  Progress(std::string label, std::uint64_t total, std::string unit, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::uint64_t n = 1);
  void finish();
  static bool stderrIsTerminal();

 private:
  void draw(bool final);

  std::string label_, unit_;
  std::uint64_t total_;
  std::atomic<std::uint64_t> done_{0};
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::atomic<std::int64_t> lastDrawNs_{0};
  std::mutex drawMutex_;
};

}  // namespace penumbra
