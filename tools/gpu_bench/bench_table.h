#pragma once
// The one table gpu_validate prints: every section adds rows here, the
// summary at the end repeats them, and any failed validation marks the run.
#include <cstdio>
#include <string>
#include <vector>

namespace penumbra::cuda::bench {

inline bool allPassed = true;
inline std::vector<std::string> table;

template <class... Args>
void row(const char* format, Args... args) {
  char text[768];
  std::snprintf(text, sizeof(text), format, args...);
  table.emplace_back(text);
  std::printf("%s\n", text);
  std::fflush(stdout);
}

/// A failure that is not a row: printed, and the run fails.
inline void fail(const std::string& what) {
  std::printf("error: %s\n", what.c_str());
  allPassed = false;
}

}  // namespace penumbra::cuda::bench
