#include "engine/diagnostics.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace penumbra {

std::string SourceLocation::str() const {
  const std::string name = file.empty() ? std::string("<input>") : file;
  if (line <= 0) return name;
  if (column <= 0) return fmt::format("{}:{}", name, line);
  return fmt::format("{}:{}:{}", name, line, column);
}

static std::string composeMessage(const SourceLocation& where, const std::string& what, const std::string& fix) {
  std::string m = where.str() + ": " + what;
  if (!fix.empty()) m += "; " + fix;
  return m;
}

static std::string summaryLine(const std::string& first, std::size_t count) {
  return count > 1 ? first + " (" + std::to_string(count) + " times)" : first;
}

InputError::InputError(const SourceLocation& where, const std::string& what, const std::string& fix)
    : std::runtime_error(composeMessage(where, what, fix)), where_(where) {}

void Diagnostics::warn(const std::string& key, const std::string& message) {
  auto [it, inserted] = entries_.try_emplace(key);
  if (inserted) {
    it->second.first = message;
    order_.push_back(key);
    if (reporting_ == Reporting::AsTheyArise) spdlog::warn("{}", message);
  }
  ++it->second.count;
}

std::vector<std::string> Diagnostics::summary() const {
  std::vector<std::string> lines;
  for (const std::string& key : order_) lines.push_back(summaryLine(entries_.at(key).first, entries_.at(key).count));
  return lines;
}

std::size_t Diagnostics::count(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? 0 : it->second.count;
}

std::size_t Diagnostics::total() const {
  std::size_t n = 0;
  for (const auto& [key, e] : entries_) n += e.count;
  return n;
}

void Diagnostics::flush() {
  for (const std::string& key : order_) {
    const Entry& e = entries_.at(key);
    if (reporting_ == Reporting::AsTheyArise && e.count == 1) continue;  // printed when it arose
    spdlog::warn("{}", summaryLine(e.first, e.count));
  }
  entries_.clear();
  order_.clear();
}

}  // namespace penumbra
