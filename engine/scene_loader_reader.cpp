#include "engine/scene_loader_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace penumbra::scene_detail {
namespace {

bool isIdentifier(const std::string& key) {
  if (key.empty()) return false;
  return std::all_of(key.begin(), key.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

std::string join(std::span<const std::string_view> words) {
  std::string out;
  for (std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

}  // namespace

std::string Node::path() const {
  if (pointer_.empty()) return "the scene";
  std::string out;
  const OrderedJson* at = &source_->root();
  std::size_t start = 1;
  while (start <= pointer_.size()) {
    std::size_t end = pointer_.find('/', start);
    if (end == std::string::npos) end = pointer_.size();
    std::string token;
    for (std::size_t i = start; i < end; ++i) {
      const bool escape = pointer_[i] == '~' && i + 1 < end;
      token += escape ? (pointer_[i + 1] == '1' ? '/' : '~') : pointer_[i];
      if (escape) ++i;
    }
    if (at != nullptr && at->is_array()) {
      out += "[" + token + "]";
      const std::size_t index = std::stoul(token);
      at = index < at->size() ? &(*at)[index] : nullptr;
    } else {
      out += out.empty() ? "" : ".";
      out += isIdentifier(token) ? token : "\"" + token + "\"";
      at = (at != nullptr && at->is_object() && at->contains(token)) ? &(*at)[token] : nullptr;
    }
    start = end + 1;
  }
  return out;
}

Node Node::member(const std::string& key) const {
  return Node(*source_, value_->at(key), pointer_ + "/" + jsonPointerToken(key));
}

Node Node::element(std::size_t index) const {
  return Node(*source_, value_->at(index), pointer_ + "/" + std::to_string(index));
}

void Node::fail(const std::string& what, const std::string& fix) const {
  // The root's messages already say "the scene ..." on their own.
  throw InputError(where(), pointer_.empty() ? what : path() + ": " + what, fix);
}

void Node::failAtKey(const std::string& what, const std::string& fix) const {
  throw InputError(keyWhere(), what, fix);
}

ObjectReader::ObjectReader(const Node& node, std::string_view kindForMessages,
                           std::span<const std::string_view> keys)
    : node_(node), kind_(kindForMessages) {
  if (!node.json().is_object())
    node.fail(fmt::format("expected {} (a JSON object {{...}}), got {}", kind_, describe(node.json())));
  std::vector<std::string> known(keys.begin(), keys.end());
  for (const auto& [key, value] : node.json().items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string suggestion = didYouMean(key, known);
    node.member(key).failAtKey(
        fmt::format("unknown key \"{}\" in {}", key, node.path()),
        suggestion.empty() ? fmt::format("{} takes these keys: {}", kind_, join(keys)) : suggestion);
  }
}

std::optional<Node> ObjectReader::get(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return node_.member(key);
}

Node ObjectReader::require(const std::string& key) const {
  if (!has(key)) node_.fail(fmt::format("{} needs a \"{}\"", kind_, key), fmt::format("add \"{}\": ...", key));
  return node_.member(key);
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  // A third of the word's length, at least two: catches "whte", "fovy",
  // "lookat", "diffuse_color"'s cousins, without suggesting nonsense.
  const std::size_t budget = std::max<std::size_t>(2, word.size() / 3);
  const std::string* best = nullptr;
  std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (d < bestDistance) {
      bestDistance = d;
      best = &c;
    }
  }
  if (best == nullptr || bestDistance > budget || bestDistance >= word.size()) return {};
  return fmt::format("did you mean \"{}\"?", *best);
}

std::string describe(const OrderedJson& value) {
  if (value.is_object()) return value.empty() ? "an empty object" : "an object";
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    return s.size() <= 40 ? "\"" + s + "\"" : "\"" + s.substr(0, 37) + "...\"";
  }
  const std::string text = value.dump();
  if (value.is_array() && text.size() > 40) return fmt::format("an array of {} elements", value.size());
  return text;
}

double readNumber(const Node& node) {
  if (!node.json().is_number()) node.fail(fmt::format("expected a number, got {}", describe(node.json())));
  return node.json().get<double>();
}

float readFloat(const Node& node) {
  const double d = readNumber(node);
  if (std::fabs(d) > double(std::numeric_limits<float>::max()))
    node.fail(fmt::format("{} is out of range: it overflows single precision", number(d)),
              "use a magnitude below 3.4e38");
  return float(d);
}

std::int64_t readInteger(const Node& node, std::int64_t min, std::int64_t max) {
  const OrderedJson& j = node.json();
  std::int64_t value = 0;
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    if (u > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
      node.fail(fmt::format("{} is too large", u), fmt::format("use an integer up to {}", max));
    value = std::int64_t(u);
  } else if (j.is_number_integer()) {
    value = j.get<std::int64_t>();
  } else if (j.is_number_float() && std::floor(j.get<double>()) == j.get<double>() &&
             std::fabs(j.get<double>()) < 9.0e18) {
    value = std::int64_t(j.get<double>());
  } else {
    node.fail(fmt::format("expected an integer, got {}", describe(j)));
  }
  if (value < min || value > max)
    node.fail(fmt::format("{} is out of range", value),
              max >= std::numeric_limits<int>::max() ? fmt::format("use an integer of at least {}", min)
                                                      : fmt::format("use an integer from {} to {}", min, max));
  return value;
}

bool readBool(const Node& node) {
  if (!node.json().is_boolean()) node.fail(fmt::format("expected true or false, got {}", describe(node.json())));
  return node.json().get<bool>();
}

std::string readString(const Node& node) {
  if (!node.json().is_string()) node.fail(fmt::format("expected a string, got {}", describe(node.json())));
  return node.json().get<std::string>();
}

Vec3 readVec3(const Node& node) {
  const OrderedJson& j = node.json();
  const bool shaped = j.is_array() && j.size() == 3 && std::all_of(j.begin(), j.end(), [](const OrderedJson& e) {
                        return e.is_number();
                      });
  if (!shaped) node.fail(fmt::format("expected an array of 3 numbers, got {}", describe(j)), "write it as [x, y, z]");
  return Vec3(readFloat(node.element(0)), readFloat(node.element(1)), readFloat(node.element(2)));
}

Vec3 readRgb(const Node& node) {
  const OrderedJson& j = node.json();
  if (j.is_number()) return Vec3(readFloat(node));
  const bool shaped = j.is_array() && j.size() == 3 && std::all_of(j.begin(), j.end(), [](const OrderedJson& e) {
                        return e.is_number();
                      });
  if (!shaped)
    node.fail(fmt::format("expected an array of 3 numbers (red, green, blue), got {}", describe(j)),
              "write it as [r, g, b], or one number for grey");
  return Vec3(readFloat(node.element(0)), readFloat(node.element(1)), readFloat(node.element(2)));
}

std::string readChoice(const Node& node, std::span<const std::string_view> choices) {
  const std::string value = readString(node);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return value;
  const std::string suggestion = didYouMean(value, std::vector<std::string>(choices.begin(), choices.end()));
  node.fail(fmt::format("unknown value \"{}\"", value),
            suggestion.empty() ? fmt::format("use one of: {}", join(choices)) : suggestion);
}

std::size_t requireArray(const Node& node, std::size_t minimum, const std::string& whatEntries) {
  if (!node.json().is_array())
    node.fail(fmt::format("expected an array of {}, got {}", whatEntries, describe(node.json())));
  if (node.json().size() < minimum)
    node.fail(fmt::format("expected at least {} {}, got {}", minimum, whatEntries, node.json().size()));
  return node.json().size();
}

std::string number(double value) { return fmt::format("{:.6g}", value); }

std::string vec3Text(const Vec3& v) { return fmt::format("[{}, {}, {}]", number(v.x), number(v.y), number(v.z)); }

}  // namespace penumbra::scene_detail
