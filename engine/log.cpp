#include "engine/log.h"

#include <memory>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace penumbra {

void initLogging(bool verbose) {
  constexpr const char* kLoggerName = "penumbra";
  std::shared_ptr<spdlog::logger> logger = spdlog::get(kLoggerName);
  if (!logger) {
    logger = spdlog::stderr_logger_mt(kLoggerName);
    logger->set_pattern("penumbra: %l: %v");
    // A warning or error must be on the terminal before a crash or exit can lose it.
    logger->flush_on(spdlog::level::warn);
    spdlog::set_default_logger(logger);
  }
  logger->set_level(verbose ? spdlog::level::debug : spdlog::level::info);
}

}  // namespace penumbra
