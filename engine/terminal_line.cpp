#include "engine/terminal_line.h"

#include <cstdio>
#include <mutex>
#include <string>

namespace penumbra {
namespace {

// One terminal, so one line and one lock for everything that writes to it.
struct TransientLine {
  std::mutex mutex;
  std::string text;
  bool drawn = false;
};

TransientLine& line() {
  static TransientLine instance;
  return instance;
}

// \r returns to the line's start and ESC[K clears what a longer line left.
void put(std::string_view text) {
  std::fputs("\r", stderr);
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fputs("\x1b[K", stderr);
}

}  // namespace

void drawTransientLine(std::string_view text) {
  TransientLine& l = line();
  std::lock_guard<std::mutex> lock(l.mutex);
  put(text);
  std::fflush(stderr);
  l.text = text;
  l.drawn = true;
}

void finishTransientLine(std::string_view text) {
  TransientLine& l = line();
  std::lock_guard<std::mutex> lock(l.mutex);
  put(text);
  std::fputs("\n", stderr);
  std::fflush(stderr);
  l.text.clear();
  l.drawn = false;
}

void abandonTransientLine() {
  TransientLine& l = line();
  std::lock_guard<std::mutex> lock(l.mutex);
  if (!l.drawn) return;
  std::fputs("\n", stderr);
  std::fflush(stderr);
  l.text.clear();
  l.drawn = false;
}

void writeAboveTransientLine(std::string_view text) {
  TransientLine& l = line();
  std::lock_guard<std::mutex> lock(l.mutex);
  if (l.drawn) std::fputs("\r\x1b[K", stderr);
  std::fwrite(text.data(), 1, text.size(), stderr);
  if (l.drawn) put(l.text);
  std::fflush(stderr);
}

}  // namespace penumbra
