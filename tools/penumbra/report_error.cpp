#include <fmt/format.h>

#include <cstdio>

#include "tools/penumbra/commands.h"

namespace penumbra::cli {

int reportError(const std::string& message) {
  fmt::print(stderr, "penumbra: error: {}\n", message);
  return 1;
}

}  // namespace penumbra::cli
