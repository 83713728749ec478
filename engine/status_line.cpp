#include "engine/status_line.h"

#include "engine/progress.h"
#include "engine/terminal_line.h"

namespace penumbra {
namespace {

// As Progress: ten redraws a second keep a terminal calm, and work shorter
// than that is not drawn until it finishes.
constexpr std::chrono::milliseconds kRedrawInterval{100};

double secondsBetween(std::chrono::steady_clock::time_point from, std::chrono::steady_clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace

std::string formatStatusLine(std::string_view label, std::string_view status, double elapsedSeconds, bool final) {
  std::string line = std::string(label) + "  " + std::string(status) + "  ";
  return line + (final ? doneIn(elapsedSeconds) : clockTime(elapsedSeconds));
}

StatusLine::StatusLine(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled && Progress::stderrIsTerminal()),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

// Abandoned without finish() (an error on the way out): the last line stays
// as drawn and the message that follows starts a line of its own.
StatusLine::~StatusLine() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_ && !finished_) abandonTransientLine();
}

void StatusLine::update(std::string status) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = std::move(status);
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - lastDraw_ < kRedrawInterval) return;
  lastDraw_ = now;
  drawTransientLine(formatStatusLine(label_, status_, secondsBetween(start_, now), false));
  drawn_ = true;
}

void StatusLine::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  if (status_.empty()) {
    if (drawn_) abandonTransientLine();
    return;
  }
  finishTransientLine(formatStatusLine(label_, status_, secondsBetween(start_, std::chrono::steady_clock::now()), true));
}

}  // namespace penumbra
