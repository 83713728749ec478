#pragma once
// Helpers shared by the scene loader's tests: a small valid scene to vary,
// and locations computed by counting characters in the test's own text.
#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <string>

#include "engine/scene_loader.h"

namespace penumbra::test {

/// Messages name this file; relative mesh paths resolve to the fixtures beside it.
inline const std::filesystem::path kInlineScene = PENUMBRA_SOURCE_DIR "/tests/engine/data/inline.json";
inline const std::string kDataDir = PENUMBRA_SOURCE_DIR "/tests/engine/data/";

/// A valid scene with `objects` as the objects array's contents and `more`
/// as extra top-level members; materials white, red and lamp exist.
inline std::string sceneWith(const std::string& objects, const std::string& more = "") {
  return "{\"format\": \"penumbra/1\",\n"
         "\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
         "\"materials\": {\"white\": {\"diffuse\": [0.5, 0.5, 0.5]}, \"red\": {\"diffuse\": [0.6, 0.1, 0.1]},\n"
         "              \"lamp\": {\"emission\": [1, 1, 1]}},\n" +
         (more.empty() ? std::string() : more + ",\n") + "\"objects\": [\n" + objects + "\n]}\n";
}

/// "file:line:col" of the first occurrence of `token` in `text` (after
/// `after`, when given), counted by hand: lines from 1, columns from 1.
inline std::string locationOf(const std::string& text, const std::string& token, const std::string& after = "") {
  const std::size_t from = after.empty() ? 0 : text.find(after);
  const std::size_t at = text.find(token, from == std::string::npos ? 0 : from);
  EXPECT_NE(at, std::string::npos) << "test bug: no " << token << " in the scene";
  int line = 1;
  std::size_t lineStart = 0;
  for (std::size_t i = 0; i < at; ++i)
    if (text[i] == '\n') {
      ++line;
      lineStart = i + 1;
    }
  return kInlineScene.string() + ":" + std::to_string(line) + ":" + std::to_string(at - lineStart + 1) + ":";
}

inline Result<Scene> parse(const std::string& json, Diagnostics& diagnostics) {
  return parseScene(json, kInlineScene, diagnostics);
}

/// The error message of a scene that must fail.
inline std::string errorOf(const std::string& json) {
  Diagnostics diagnostics;
  const Result<Scene> r = parse(json, diagnostics);
  if (r.ok()) {
    ADD_FAILURE() << "the scene loaded but should not have:\n" << json;
    return {};
  }
  return r.error().message;
}

/// Asserts that the scene fails at `token` (after `after`) with every one of `words` in the message.
inline void expectErrorAt(const std::string& json, const std::string& token, std::initializer_list<std::string> words,
                          const std::string& after = "") {
  const std::string message = errorOf(json);
  const std::string where = locationOf(json, token, after);
  EXPECT_EQ(message.rfind(where, 0), 0u) << "expected the message to start with " << where << "\n  got: " << message;
  for (const std::string& w : words) EXPECT_NE(message.find(w), std::string::npos) << "no \"" << w << "\" in: " << message;
}

}  // namespace penumbra::test
