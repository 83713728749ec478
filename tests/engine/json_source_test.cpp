#include "engine/json_source.h"

#include <gtest/gtest.h>

#include <string>

namespace penumbra {
namespace {

// Line and column as a person counts them in the text below (columns in
// characters: the "ü" is two bytes but one column).
constexpr const char* kSample =
    "{\n"
    "  \"a\": 1,\n"
    "  \"b\": [10, {\"c\": \"x\"}],\n"
    "  \"\xC3\xBC\": true\n"
    "}\n";

std::string errorOf(const std::string& text) {
  try {
    JsonSource::parse(text, "t.json");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text;
  return {};
}

TEST(JsonSource, ValuesKnowTheirLineAndColumn) {
  const JsonSource s = JsonSource::parse(kSample, "t.json");
  EXPECT_EQ(s.locate("/a").str(), "t.json:2:8");
  EXPECT_EQ(s.locate("/b").str(), "t.json:3:8");
  EXPECT_EQ(s.locate("/b/0").str(), "t.json:3:9");
  EXPECT_EQ(s.locate("/b/1").str(), "t.json:3:13");
  EXPECT_EQ(s.locate("/b/1/c").str(), "t.json:3:19");
  EXPECT_EQ(s.locate("/\xC3\xBC").str(), "t.json:4:8");
  EXPECT_EQ(s.locate("").str(), "t.json:1:1");
}

TEST(JsonSource, KeysKnowTheirLineAndColumn) {
  const JsonSource s = JsonSource::parse(kSample, "t.json");
  EXPECT_EQ(s.locateKey("/a").str(), "t.json:2:3");
  EXPECT_EQ(s.locateKey("/b/1/c").str(), "t.json:3:14");
  EXPECT_EQ(s.locateKey("/b/0").str(), "t.json:3:9");  // array elements have no key: the value's place
}

TEST(JsonSource, UnknownPointerFallsBackToTheNearestEnclosingValue) {
  const JsonSource s = JsonSource::parse(kSample, "t.json");
  EXPECT_EQ(s.locate("/b/1/missing").str(), "t.json:3:13");
}

TEST(JsonSource, KeepsTheDocumentAndItsOrder) {
  const JsonSource s = JsonSource::parse(kSample, "t.json");
  EXPECT_EQ(s.root()["b"][1]["c"], "x");
  EXPECT_EQ(s.root().begin().key(), "a");
  EXPECT_EQ(s.fileName(), "t.json");
}

TEST(JsonSource, PointerTokensAreEscaped) {
  EXPECT_EQ(jsonPointerToken("a/b~c"), "a~1b~0c");
  const JsonSource s = JsonSource::parse("{\"a/b\": [1, 2]}", "t.json");
  EXPECT_EQ(s.locate("/a~1b/1").str(), "t.json:1:13");
}

TEST(JsonSource, MissingCommaBetweenMembers) {
  const std::string m = errorOf("{\n  \"a\": 1\n  \"b\": 2\n}\n");
  EXPECT_NE(m.find("t.json:3:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("expected ',' or '}' after an object member"), std::string::npos) << m;
}

TEST(JsonSource, TrailingCommaInObject) {
  const std::string m = errorOf("{\"a\": 1,}");
  EXPECT_NE(m.find("t.json:1:9:"), std::string::npos) << m;
  EXPECT_NE(m.find("no comma before '}'"), std::string::npos) << m;
}

TEST(JsonSource, TrailingCommaInArray) {
  const std::string m = errorOf("[1, 2,]");
  EXPECT_NE(m.find("t.json:1:7:"), std::string::npos) << m;
  EXPECT_NE(m.find("no comma before ']'"), std::string::npos) << m;
}

TEST(JsonSource, MissingColon) {
  const std::string m = errorOf("{\"a\" 1}");
  EXPECT_NE(m.find("t.json:1:6:"), std::string::npos) << m;
  EXPECT_NE(m.find("expected ':'"), std::string::npos) << m;
}

TEST(JsonSource, UnclosedArrayAtEndOfFile) {
  const std::string m = errorOf("{\"a\": [1, 2\n");
  EXPECT_NE(m.find("t.json:2:1:"), std::string::npos) << m;
  EXPECT_NE(m.find("expected ',' or ']'"), std::string::npos) << m;
  EXPECT_NE(m.find("end of the file"), std::string::npos) << m;
}

TEST(JsonSource, InvalidLiteral) {
  const std::string m = errorOf("{\"a\": tru}");
  EXPECT_NE(m.find("t.json:1:7:"), std::string::npos) << m;
  EXPECT_NE(m.find("invalid literal"), std::string::npos) << m;
}

TEST(JsonSource, UnterminatedString) {
  const std::string m = errorOf("{\"a\": \"abc");
  EXPECT_NE(m.find("t.json:1:7:"), std::string::npos) << m;
  EXPECT_NE(m.find("missing closing quote"), std::string::npos) << m;
}

TEST(JsonSource, TextAfterTheDocument) {
  const std::string m = errorOf("{}\n{}");
  EXPECT_NE(m.find("t.json:2:1:"), std::string::npos) << m;
  EXPECT_NE(m.find("end of the file after the top-level value"), std::string::npos) << m;
}

TEST(JsonSource, EmptyText) {
  const std::string m = errorOf("");
  EXPECT_NE(m.find("t.json:1:1:"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a value"), std::string::npos) << m;
}

TEST(JsonSource, DuplicateKeyIsAnError) {
  const std::string m = errorOf("{\"a\": 1,\n \"a\": 2}");
  EXPECT_NE(m.find("t.json:2:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("duplicate key \"a\""), std::string::npos) << m;
  EXPECT_NE(m.find("line 1, column 2"), std::string::npos) << m;
}

TEST(JsonSource, SameKeyInDifferentObjectsIsFine) {
  const JsonSource s = JsonSource::parse("{\"x\": {\"a\": 1}, \"y\": {\"a\": 2}}", "t.json");
  EXPECT_EQ(s.root()["y"]["a"], 2);
}

TEST(JsonSource, NumberOverflowingToInfinity) {
  const std::string m = errorOf("{\"r\": 1e999}");
  EXPECT_NE(m.find("t.json:1:7:"), std::string::npos) << m;
  EXPECT_NE(m.find("1e999"), std::string::npos) << m;
  EXPECT_NE(m.find("infinity"), std::string::npos) << m;
}

std::string nested(std::size_t levels) { return std::string(levels, '[') + std::string(levels, ']'); }

TEST(JsonSource, NestingUpToTheLimitParses) {
  const JsonSource s = JsonSource::parse(nested(kMaxJsonNesting), "t.json");
  EXPECT_TRUE(s.root().is_array());
}

TEST(JsonSource, NestingPastTheLimitIsRefusedWhereItStarts) {
  const std::string m = errorOf(nested(kMaxJsonNesting + 1));
  EXPECT_NE(m.find("t.json:1:" + std::to_string(kMaxJsonNesting + 1) + ":"), std::string::npos) << m;
  EXPECT_NE(m.find("nested more than 256 deep"), std::string::npos) << m;
}

// 200,000 levels took more than 7 GB before the limit; now the parser stops
// at level 257, having stored 256 levels.
TEST(JsonSource, VeryDeepNestingIsRefusedEarly) {
  const std::string m = errorOf(nested(200000));
  EXPECT_NE(m.find("t.json:1:257:"), std::string::npos) << m;
}

}  // namespace
}  // namespace penumbra
