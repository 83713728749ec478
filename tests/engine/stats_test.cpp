#include "engine/stats.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace penumbra {
namespace {

TEST(Stats, SetReplacesInPlaceAndKeepsOrder) {
  Stats s;
  s.set("device", std::string("cpu"));
  s.set("rays", std::int64_t(10));
  s.set("device", std::string("cuda"));
  ASSERT_EQ(s.entries().size(), 2u);
  EXPECT_EQ(s.entries()[0].first, "device");
  EXPECT_EQ(std::get<std::string>(s.entries()[0].second), "cuda");
  EXPECT_EQ(s.entries()[1].first, "rays");
}

TEST(Stats, AddCountsFromZero) {
  Stats s;
  s.add("rays.primary", 5);
  s.add("rays.primary", 7);
  ASSERT_NE(s.find("rays.primary"), nullptr);
  EXPECT_EQ(std::get<std::int64_t>(*s.find("rays.primary")), 12);
  EXPECT_EQ(s.find("rays.shadow"), nullptr);
}

TEST(Stats, NumberConvertsAndFallsBack) {
  Stats s;
  s.set("count", std::int64_t(3));
  s.set("seconds", 1.5);
  s.set("name", std::string("x"));
  EXPECT_DOUBLE_EQ(s.number("count"), 3.0);
  EXPECT_DOUBLE_EQ(s.number("seconds"), 1.5);
  EXPECT_DOUBLE_EQ(s.number("name", -1.0), -1.0);
  EXPECT_DOUBLE_EQ(s.number("missing", 42.0), 42.0);
}

TEST(Stats, MergeAddsCountersAndTakesOtherValues) {
  Stats a, b;
  a.add("rays", 10);
  a.set("seconds", 1.0);
  a.set("device", std::string("cpu"));
  b.add("rays", 5);
  b.set("seconds", 2.0);
  b.set("patches", std::int64_t(7));
  a.merge(b);
  EXPECT_DOUBLE_EQ(a.number("rays"), 15.0);
  EXPECT_DOUBLE_EQ(a.number("seconds"), 2.0);
  EXPECT_DOUBLE_EQ(a.number("patches"), 7.0);
  EXPECT_EQ(std::get<std::string>(*a.find("device")), "cpu");
  ASSERT_EQ(a.entries().size(), 4u);
  EXPECT_EQ(a.entries()[3].first, "patches");
}

TEST(Stats, JsonNestsDottedKeysInOrder) {
  Stats s;
  s.set("device", std::string("cpu"));
  s.set("bvh.build_seconds", 0.25);
  s.add("rays.primary", 1000);
  s.set("bvh.nodes", std::int64_t(511));
  s.set("solver.final.residual", 1e-5);
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(s.toJson());
  EXPECT_EQ(j["device"], "cpu");
  EXPECT_DOUBLE_EQ(j["bvh"]["build_seconds"].get<double>(), 0.25);
  EXPECT_EQ(j["bvh"]["nodes"].get<std::int64_t>(), 511);
  EXPECT_EQ(j["rays"]["primary"].get<std::int64_t>(), 1000);
  EXPECT_DOUBLE_EQ(j["solver"]["final"]["residual"].get<double>(), 1e-5);
  // Groups appear where their first key was recorded.
  std::vector<std::string> top;
  for (const auto& [key, value] : j.items()) top.push_back(key);
  EXPECT_EQ(top, (std::vector<std::string>{"device", "bvh", "rays", "solver"}));
  std::vector<std::string> bvh;
  for (const auto& [key, value] : j["bvh"].items()) bvh.push_back(key);
  EXPECT_EQ(bvh, (std::vector<std::string>{"build_seconds", "nodes"}));
}

TEST(Stats, JsonKeepsBothWhenAValueAndAGroupShareAName) {
  Stats s;
  s.set("render", std::string("path"));
  s.set("render.seconds", 3.0);
  s.set("bvh.nodes", std::int64_t(3));
  s.set("bvh", std::string("embree"));
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(s.toJson());
  EXPECT_EQ(j["render"], "path");
  EXPECT_DOUBLE_EQ(j["render.seconds"].get<double>(), 3.0);
  EXPECT_EQ(j["bvh"]["nodes"].get<std::int64_t>(), 3);
  EXPECT_EQ(j["bvh"][""], "embree");
}

TEST(Stats, JsonWritesNonFiniteNumbersAsNull) {
  Stats s;
  s.set("residual", std::numeric_limits<double>::quiet_NaN());
  const nlohmann::json j = nlohmann::json::parse(s.toJson());
  EXPECT_TRUE(j["residual"].is_null());
}

TEST(Stats, SummaryAlignsValuesAndFormatsByKind) {
  Stats s;
  s.set("device", std::string("cpu"));
  s.add("rays.primary", 1234567);
  s.set("bvh.build_seconds", 0.0125);
  s.set("render_seconds", 125.3);
  s.set("solver.residual", 1.234567e-5);
  s.set("bvh.bytes", std::int64_t(3 * 1024 * 1024 / 2));
  const std::string expected =
      "  device             cpu\n"
      "  rays.primary       1,234,567\n"
      "  bvh.build_seconds  12.5 ms\n"
      "  render_seconds     2m 05.3s\n"
      "  solver.residual    1.235e-05\n"
      "  bvh.bytes          1.5 MiB\n";
  EXPECT_EQ(s.summary(), expected);
}

TEST(Stats, SummaryOfShortDurationsAndNegativeCounts) {
  Stats s;
  s.set("a_seconds", 4.5e-5);
  s.set("b_seconds", 2.0);
  s.set("delta", std::int64_t(-1234));
  EXPECT_EQ(s.summary(), "  a_seconds  45 us\n  b_seconds  2 s\n  delta      -1,234\n");
}

}  // namespace
}  // namespace penumbra
