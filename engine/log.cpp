#include "engine/log.h"

#include <memory>
#include <mutex>
#include <string_view>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include "engine/terminal_line.h"

namespace penumbra {
namespace {

/// Standard error, written above a progress line being drawn so that a
/// message never lands in the middle of a bar.
class StderrAboveProgressSink final : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(message, formatted);
    writeAboveTransientLine(std::string_view(formatted.data(), formatted.size()));
  }
  void flush_() override {}  // every message is flushed as it is written
};

}  // namespace

void initLogging(bool verbose) {
  constexpr const char* kLoggerName = "penumbra";
  std::shared_ptr<spdlog::logger> logger = spdlog::get(kLoggerName);
  if (!logger) {
    logger = std::make_shared<spdlog::logger>(kLoggerName, std::make_shared<StderrAboveProgressSink>());
    logger->set_pattern("penumbra: %l: %v");
    // A warning or error must be on the terminal before a crash or exit can lose it.
    logger->flush_on(spdlog::level::warn);
    spdlog::set_default_logger(logger);
  }
  logger->set_level(verbose ? spdlog::level::debug : spdlog::level::info);
}

}  // namespace penumbra
