#pragma once
// Internal to the scene loader: JSON values that know where they came from,
// and typed reads that throw InputError at the offending value with what was
// expected. Every section reader is written in terms of these, so every
// message has the same shape: "file:line:col: camera.eye: expected ...; fix".
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/json_source.h"
#include "engine/math.h"

namespace penumbra::scene_detail {

/// A JSON value with its JSON pointer in the source.
class Node {
 public:
  Node(const JsonSource& source, const OrderedJson& value, std::string pointer)
      : source_(&source), value_(&value), pointer_(std::move(pointer)) {}

  const OrderedJson& json() const { return *value_; }
  const JsonSource& source() const { return *source_; }
  const std::string& pointer() const { return pointer_; }
  SourceLocation where() const { return source_->locate(pointer_); }
  SourceLocation keyWhere() const { return source_->locateKey(pointer_); }
  /// The value's place in words: "objects[3].radius", or "the scene" for the root.
  std::string path() const;

  Node member(const std::string& key) const;
  Node element(std::size_t index) const;

  /// Throws InputError at this value: "<path>: <what>; <fix>".
  [[noreturn]] void fail(const std::string& what, const std::string& fix = {}) const;
  /// Throws InputError at this value's key (for unknown or misplaced keys).
  [[noreturn]] void failAtKey(const std::string& what, const std::string& fix = {}) const;

 private:
  const JsonSource* source_;
  const OrderedJson* value_;
  std::string pointer_;
};

/// A JSON object whose keys are all known up front: constructing it rejects
/// any other key at that key's location, suggesting the nearest known one.
class ObjectReader {
 public:
  ObjectReader(const Node& node, std::string_view kindForMessages, std::span<const std::string_view> keys);
  ObjectReader(const Node& node, std::string_view kindForMessages, std::initializer_list<std::string_view> keys)
      : ObjectReader(node, kindForMessages, std::span<const std::string_view>(keys.begin(), keys.size())) {}

  const Node& node() const { return node_; }
  bool has(const std::string& key) const { return node_.json().contains(key); }
  std::optional<Node> get(const std::string& key) const;
  /// The member, or an error at the object saying it is needed.
  Node require(const std::string& key) const;

 private:
  Node node_;
  std::string kind_;
};

/// "did you mean \"fov_y\"?" when a candidate is within a few edits, else "".
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);
std::size_t editDistance(std::string_view a, std::string_view b);

/// A short rendering of a value for messages ("[1, 2]", "\"abc\"", "an object").
std::string describe(const OrderedJson& value);

double readNumber(const Node& node);
/// A number that is also finite as a float (1e300 is a double but not a float).
float readFloat(const Node& node);
std::int64_t readInteger(const Node& node, std::int64_t min, std::int64_t max);
bool readBool(const Node& node);
std::string readString(const Node& node);
Vec3 readVec3(const Node& node);
/// A colour: [r, g, b], or one number for grey.
Vec3 readRgb(const Node& node);
/// One of `choices`, or an error listing them with the nearest one.
std::string readChoice(const Node& node, std::span<const std::string_view> choices);
inline std::string readChoice(const Node& node, std::initializer_list<std::string_view> choices) {
  return readChoice(node, std::span<const std::string_view>(choices.begin(), choices.size()));
}
/// An array of at least `minimum` entries.
std::size_t requireArray(const Node& node, std::size_t minimum, const std::string& whatEntries);

/// Formats a number for messages without float noise (0.1, not 0.100000001).
std::string number(double value);
std::string vec3Text(const Vec3& v);

}  // namespace penumbra::scene_detail
