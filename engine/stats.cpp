#include "engine/stats.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace penumbra {

namespace {

using Json = nlohmann::ordered_json;

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

/// 1234567 -> "1,234,567": counts of rays and patches run to billions.
std::string groupThousands(std::int64_t n) {
  const std::string digits = std::to_string(n < 0 ? -(n + 1) + std::uint64_t(1) : std::uint64_t(n));
  std::string grouped;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) grouped += ',';
    grouped += digits[i];
  }
  return n < 0 ? "-" + grouped : grouped;
}

/// Durations in the unit that keeps three or four significant digits.
std::string formatSeconds(double s) {
  const double a = std::abs(s);
  if (a == 0.0) return "0 s";
  if (a < 1e-3) return fmt::format("{:.3g} us", s * 1e6);
  if (a < 1.0) return fmt::format("{:.3g} ms", s * 1e3);
  if (a < 60.0) return fmt::format("{:.3g} s", s);
  const auto minutes = static_cast<std::int64_t>(a / 60.0);
  return fmt::format("{}{}m {:04.1f}s", s < 0 ? "-" : "", minutes, a - 60.0 * double(minutes));
}

std::string formatBytes(std::int64_t bytes) {
  const double b = double(bytes);
  if (std::abs(b) < 1024.0) return fmt::format("{} B", bytes);
  if (std::abs(b) < 1024.0 * 1024.0) return fmt::format("{:.1f} KiB", b / 1024.0);
  if (std::abs(b) < 1024.0 * 1024.0 * 1024.0) return fmt::format("{:.1f} MiB", b / (1024.0 * 1024.0));
  return fmt::format("{:.2f} GiB", b / (1024.0 * 1024.0 * 1024.0));
}

std::string formatValue(const std::string& key, const Stats::Value& value) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) {
    if (endsWith(key, "bytes")) return formatBytes(*i);
    return groupThousands(*i);
  }
  if (const auto* d = std::get_if<double>(&value)) {
    if (endsWith(key, "seconds")) return formatSeconds(*d);
    if (std::isnan(*d)) return "nan";
    if (std::isinf(*d)) return *d > 0 ? "inf" : "-inf";
    return fmt::format("{:.4g}", *d);
  }
  return std::get<std::string>(value);
}

Json toJsonValue(const Stats::Value& value) {
  return std::visit([](const auto& v) { return Json(v); }, value);
}

/// Walks "a.b.c" down to the object that should hold "c", creating groups
/// on the way; nullptr when a plain value already sits where a group belongs.
Json* groupFor(Json& root, std::string_view key, std::string& leaf) {
  Json* node = &root;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string_view::npos; dot = key.find('.', start)) {
    const std::string part(key.substr(start, dot - start));
    Json& child = (*node)[part];
    if (child.is_null()) child = Json::object();
    if (!child.is_object()) return nullptr;
    node = &child;
    start = dot + 1;
  }
  leaf = std::string(key.substr(start));
  return node;
}

}  // namespace

void Stats::set(const std::string& key, Value v) {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == key; });
  if (it != entries_.end()) it->second = std::move(v);
  else entries_.emplace_back(key, std::move(v));
}

void Stats::add(const std::string& key, std::int64_t n) {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == key; });
  if (it == entries_.end()) {
    entries_.emplace_back(key, n);
  } else if (auto* i = std::get_if<std::int64_t>(&it->second)) {
    *i += n;
  } else if (auto* d = std::get_if<double>(&it->second)) {
    *d += double(n);
  } else {
    it->second = n;  // a counter replaces text: the later use of the key wins
  }
}

const Stats::Value* Stats::find(const std::string& key) const {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == key; });
  return it == entries_.end() ? nullptr : &it->second;
}

double Stats::number(const std::string& key, double fallback) const {
  const Value* v = find(key);
  if (!v) return fallback;
  if (const auto* i = std::get_if<std::int64_t>(v)) return double(*i);
  if (const auto* d = std::get_if<double>(v)) return *d;
  return fallback;
}

void Stats::merge(const Stats& other) {
  for (const auto& [key, value] : other.entries_) {
    const Value* mine = find(key);
    const auto* count = std::get_if<std::int64_t>(&value);
    if (mine && count && std::holds_alternative<std::int64_t>(*mine)) add(key, *count);
    else set(key, value);
  }
}

std::string Stats::toJson() const {
  Json root = Json::object();
  for (const auto& [key, value] : entries_) {
    std::string leaf;
    Json* group = groupFor(root, key, leaf);
    if (group && !(group->contains(leaf) && (*group)[leaf].is_object())) {
      (*group)[leaf] = toJsonValue(value);
    } else if (!root.contains(key)) {
      // "a" = 1 then "a.b" = 2: a value and a group can not share a name, so
      // the later one keeps its full dotted key at the top.
      root[key] = toJsonValue(value);
    } else {
      // "a.b" = 2 then "a" = 1: the group is there first; the value joins it
      // under the empty name rather than replace it.
      root[key][""] = toJsonValue(value);
    }
  }
  // NaN and infinity have no JSON spelling; nlohmann writes them as null.
  return root.dump(2) + "\n";
}

std::string Stats::summary() const {
  std::size_t width = 0;
  for (const auto& entry : entries_) width = std::max(width, entry.first.size());
  std::string out;
  for (const auto& [key, value] : entries_) out += fmt::format("  {:<{}}  {}\n", key, width, formatValue(key, value));
  return out;
}

}  // namespace penumbra
