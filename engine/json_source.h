#pragma once
// JSON text parsed together with a source map, so that every later check on a
// value can name the line and column it came from (pbrt-v4 keeps a FileLoc on
// every token for the same reason). Keys are addressed by JSON pointer
// (RFC 6901): "/objects/3/radius".
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/diagnostics.h"

namespace penumbra {

using OrderedJson = nlohmann::ordered_json;

/// The deepest nesting of arrays and objects parsed. Each level's source map
/// holds its whole JSON pointer, so unbounded depth would cost memory
/// quadratic in the file's length (and the DOM's destructor recurses).
inline constexpr std::size_t kMaxJsonNesting = 256;

class JsonSource {
 public:
  /// Parses `text`. Throws InputError at the offending character when the
  /// text is not JSON, when an object repeats a key, or when a number
  /// overflows to infinity. `fileName` is used in locations only.
  static JsonSource parse(std::string_view text, std::string fileName);

  const OrderedJson& root() const { return root_; }
  const std::string& fileName() const { return fileName_; }

  /// Where the value at `pointer` starts; for a pointer the file does not
  /// hold, the nearest enclosing value that it does.
  SourceLocation locate(const std::string& pointer) const;
  /// Where the key naming the member at `pointer` starts (the value's place
  /// for array elements and the root).
  SourceLocation locateKey(const std::string& pointer) const;

  /// Replaces (or adds) the value at `pointer`, creating the objects on the
  /// way that the file lacks; `origin` ("--set camera.fov_y=30") is where
  /// every later message about that value or anything inside it points.
  /// Throws InputError at `origin` when the way passes through a value that
  /// is neither an object nor an array, or an array index past its end.
  void override(const std::string& pointer, OrderedJson value, const std::string& origin);

 private:
  JsonSource() = default;
  SourceLocation atOffset(std::size_t offset) const;

  friend class JsonSourceBuilder;
  OrderedJson root_;
  std::string fileName_;
  std::vector<std::size_t> lineStarts_;  // byte offset of each line's first character
  std::string text_;                     // kept to count columns in characters, not bytes
  std::unordered_map<std::string, std::size_t> valueOffsets_;
  std::unordered_map<std::string, std::size_t> keyOffsets_;
  std::vector<std::pair<std::string, std::string>> overrides_;  // (pointer, origin), later ones win
};

/// One JSON-pointer reference token: "~" and "/" escaped as RFC 6901 says.
std::string jsonPointerToken(std::string_view key);

}  // namespace penumbra
