#pragma once
// Figures of a run, in the order they were recorded: printed as the summary
// at the end of a command and written by --stats as JSON. Groups nest with
// "phase.key" names ("bvh.build_seconds").
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace penumbra {

class Stats {
 public:
  using Value = std::variant<std::int64_t, double, std::string>;

  void set(const std::string& key, Value v);
  void add(const std::string& key, std::int64_t n);  // counters; starts at 0
  const Value* find(const std::string& key) const;
  double number(const std::string& key, double fallback = 0.0) const;
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }
  void merge(const Stats& other);

  /// Nested JSON: "bvh.build_seconds" becomes {"bvh": {"build_seconds": ...}}.
  std::string toJson() const;
  /// A few aligned lines for a terminal.
  std::string summary() const;

 private:
  std::vector<std::pair<std::string, Value>> entries_;
};

}  // namespace penumbra
