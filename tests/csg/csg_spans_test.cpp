#include "csg/csg_spans.h"

#include <gtest/gtest.h>

namespace penumbra {
namespace {

constexpr float kEps = 1e-4f;

CsgSpanList listOf(std::initializer_list<std::pair<float, float>> spans, std::uint16_t leaf) {
  CsgSpanList l{};
  for (const auto& [a, b] : spans) l.push({{a, leaf, 0, 0}, {b, leaf, 0, 0}});
  return l;
}

void expectSpans(const CsgSpanList& l, std::initializer_list<std::pair<float, float>> expected) {
  ASSERT_EQ(l.count, int(expected.size()));
  int i = 0;
  for (const auto& [a, b] : expected) {
    EXPECT_FLOAT_EQ(l.spans[i].enter.t, a) << "span " << i;
    EXPECT_FLOAT_EQ(l.spans[i].exit.t, b) << "span " << i;
    ++i;
  }
}

TEST(CsgSpans, UnionMergesOverlapsAndKeepsGaps) {
  CsgSpanList out;
  unionSpans(listOf({{0, 2}, {5, 6}}, 0), listOf({{1, 3}, {7, 8}}, 1), kEps, out);
  expectSpans(out, {{0, 3}, {5, 6}, {7, 8}});
  EXPECT_EQ(out.spans[0].exit.leaf, 1);  // the far end came from the second operand
}

TEST(CsgSpans, UnionOfTouchingSpansHasNoInnerBoundary) {
  CsgSpanList out;
  unionSpans(listOf({{0, 1}}, 0), listOf({{1.00001f, 2}}, 1), kEps, out);  // touching up to rounding
  expectSpans(out, {{0, 2}});
}

TEST(CsgSpans, IntersectionKeepsOverlapsOnly) {
  CsgSpanList out;
  intersectSpans(listOf({{0, 4}, {6, 9}}, 0), listOf({{1, 2}, {3, 7}, {8, 10}}, 1), kEps, out);
  expectSpans(out, {{1, 2}, {3, 4}, {6, 7}, {8, 9}});
  EXPECT_EQ(out.spans[1].enter.leaf, 1);
  EXPECT_EQ(out.spans[1].exit.leaf, 0);
}

TEST(CsgSpans, IntersectionOfTouchingSpansIsEmpty) {
  CsgSpanList out;
  intersectSpans(listOf({{0, 1}}, 0), listOf({{1, 2}}, 1), kEps, out);
  EXPECT_EQ(out.count, 0);
}

TEST(CsgSpans, IntersectionTieKeepsFirstOperandsSurface) {
  CsgSpanList out;
  intersectSpans(listOf({{1, 3}}, 0), listOf({{1.00001f, 2.99999f}}, 1), kEps, out);
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.spans[0].enter.leaf, 0);
  EXPECT_EQ(out.spans[0].exit.leaf, 0);
}

TEST(CsgSpans, DifferenceSplitsAndFlips) {
  CsgSpanList out;
  subtractSpans(listOf({{0, 10}}, 0), listOf({{2, 3}, {5, 6}}, 1), kEps, out);
  expectSpans(out, {{0, 2}, {3, 5}, {6, 10}});
  EXPECT_EQ(out.spans[0].enter.flipped, 0);
  EXPECT_EQ(out.spans[0].exit.flipped, 1);
  EXPECT_EQ(out.spans[1].enter.flipped, 1);
  EXPECT_EQ(out.spans[1].enter.leaf, 1);
  EXPECT_EQ(out.spans[2].exit.flipped, 0);
}

TEST(CsgSpans, DifferenceWithOverhangingCuts) {
  CsgSpanList out;
  // The first cut starts before the span, the last one ends after it; one cut spans a gap of a.
  subtractSpans(listOf({{0, 4}, {6, 10}}, 0), listOf({{-1, 1}, {3, 7}, {9, 12}}, 1), kEps, out);
  expectSpans(out, {{1, 3}, {7, 9}});
}

TEST(CsgSpans, SelfDifferenceIsEmpty) {
  CsgSpanList out;
  subtractSpans(listOf({{1, 2}, {3, 4}}, 0), listOf({{1, 2}, {3, 4}}, 1), kEps, out);
  EXPECT_EQ(out.count, 0);
  // Rounding apart, still nothing: no sliver survives.
  subtractSpans(listOf({{1, 2}}, 0), listOf({{1.00001f, 1.99999f}}, 1), kEps, out);
  EXPECT_EQ(out.count, 0);
}

TEST(CsgSpans, InfiniteEndsOfHalfSpaces) {
  CsgSpanList out;
  subtractSpans(listOf({{-kInfinity, 5}}, 0), listOf({{-kInfinity, 2}}, 1), kEps, out);
  expectSpans(out, {{2, 5}});
  intersectSpans(listOf({{-kInfinity, 5}}, 0), listOf({{3, kInfinity}}, 1), kEps, out);
  expectSpans(out, {{3, 5}});
  unionSpans(listOf({{-kInfinity, 5}}, 0), listOf({{3, kInfinity}}, 1), kEps, out);
  expectSpans(out, {{-kInfinity, kInfinity}});
}

}  // namespace
}  // namespace penumbra
