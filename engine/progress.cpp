#include "engine/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/terminal_line.h"

namespace penumbra {

namespace {

constexpr int kBarWidth = 30;
constexpr std::int64_t kRedrawIntervalNs = 100'000'000;  // ten redraws a second keep a terminal calm

/// Three significant digits or so, with k and M past ten thousand.
std::string rate(double perSecond) {
  if (perSecond >= 1e7) return fmt::format("{:.0f}M", perSecond / 1e6);
  if (perSecond >= 1e6) return fmt::format("{:.1f}M", perSecond / 1e6);
  if (perSecond >= 1e4) return fmt::format("{:.0f}k", perSecond / 1e3);
  if (perSecond >= 100) return fmt::format("{:.0f}", perSecond);
  if (perSecond >= 10) return fmt::format("{:.1f}", perSecond);
  return fmt::format("{:.2f}", perSecond);
}

}  // namespace

std::string clockTime(double seconds) {
  const auto total = static_cast<std::int64_t>(std::llround(std::max(0.0, seconds)));
  const std::int64_t h = total / 3600, m = (total / 60) % 60, s = total % 60;
  if (h > 0) return fmt::format("{}:{:02}:{:02}", h, m, s);
  return fmt::format("{}:{:02}", m, s);
}

std::string doneIn(double seconds) {
  return seconds < 60.0 ? fmt::format("done in {:.1f} s", seconds) : "done in " + clockTime(seconds);
}

std::string formatProgressLine(std::string_view label, std::uint64_t done, std::uint64_t total, std::string_view unit,
                               double elapsedSeconds, bool final) {
  done = std::min(done, total);
  const double fraction = total == 0 ? 1.0 : double(done) / double(total);
  const int filled = int(fraction * kBarWidth);
  const int percent = int(fraction * 100.0);
  std::string line = fmt::format("{}  [{}{}]  {:3}%", label, std::string(std::size_t(filled), '#'),
                                 std::string(std::size_t(kBarWidth - filled), '.'), percent);
  const bool timed = elapsedSeconds > 0.0;
  if (timed && done > 0) line += fmt::format("  {} {}/s", rate(double(done) / elapsedSeconds), unit);
  if (final) {
    line += "  " + doneIn(elapsedSeconds);
  } else if (timed && done > 0) {
    line += "  ETA " + clockTime(elapsedSeconds * double(total - done) / double(done));
  } else {
    line += "  ETA -:--";
  }
  return line;
}

Progress::Progress(std::string label, std::uint64_t total, std::string unit, bool enabled)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled && stderrIsTerminal()),
      start_(std::chrono::steady_clock::now()) {}

// Work abandoned without finish() (an error on the way out) keeps its last
// line as drawn, not a "done"; the message that follows starts a line of its own.
Progress::~Progress() {
  std::lock_guard<std::mutex> lock(drawMutex_);
  if (finished_ || !enabled_) return;
  finished_ = true;
  if (lastDrawNs_.load(std::memory_order_relaxed) != 0) abandonTransientLine();
}

bool Progress::stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

void Progress::advance(std::uint64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  if (!enabled_) return;
  const std::int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start_).count();
  std::int64_t last = lastDrawNs_.load(std::memory_order_relaxed);
  if (now - last < kRedrawIntervalNs) return;
  // One thread wins the right to draw this interval; the others carry on working.
  if (!lastDrawNs_.compare_exchange_strong(last, now, std::memory_order_relaxed)) return;
  draw(false);
}

void Progress::finish() {
  {
    std::lock_guard<std::mutex> lock(drawMutex_);
    if (finished_) return;
    finished_ = true;
  }
  if (enabled_) draw(true);
}

void Progress::draw(bool final) {
  std::lock_guard<std::mutex> lock(drawMutex_);
  if (finished_ && !final) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string line =
      formatProgressLine(label_, done_.load(std::memory_order_relaxed), total_, unit_, elapsed, final);
  if (final)
    finishTransientLine(line);
  else
    drawTransientLine(line);
}

}  // namespace penumbra
