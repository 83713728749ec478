#include "engine/progress.h"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace penumbra {
namespace {

TEST(Progress, LineShowsBarPercentRateAndTimeLeft) {
  // 62 of 100 tiles in 2 s: 31 tiles/s, 38 left take 1.23 s.
  EXPECT_EQ(formatProgressLine("render", 62, 100, "tiles", 2.0, false),
            "render  [##################............]   62%  31.0 tiles/s  ETA 0:01");
}

TEST(Progress, LineBeforeAnyWorkHasNoRate) {
  EXPECT_EQ(formatProgressLine("solve", 0, 10, "iterations", 0.5, false),
            "solve  [..............................]    0%  ETA -:--");
}

TEST(Progress, FinalLineShowsTotalTime) {
  EXPECT_EQ(formatProgressLine("render", 4096, 4096, "tiles", 2.0, true),
            "render  [##############################]  100%  2048 tiles/s  done in 2.0 s");
  EXPECT_TRUE(formatProgressLine("render", 10, 10, "rows", 3725.0, true).ends_with("  done in 1:02:05"));
}

TEST(Progress, LongEtaUsesHoursAndLargeRatesUseSuffixes) {
  // 1.5M of 3M rays in 1 s; 1 of 10000 tiles after 1 s leaves 9999 s = 2:46:39.
  EXPECT_EQ(formatProgressLine("trace", 1500000, 3000000, "rays", 1.0, false),
            "trace  [###############...............]   50%  1.5M rays/s  ETA 0:01");
  EXPECT_EQ(formatProgressLine("render", 1, 10000, "tiles", 1.0, false),
            "render  [..............................]    0%  1.00 tiles/s  ETA 2:46:39");
}

TEST(Progress, OverrunAndEmptyTotalsStayAtOneHundredPercent) {
  const std::string full = "x  [##############################]  100%";
  EXPECT_EQ(formatProgressLine("x", 12, 10, "u", 1.0, false).substr(0, full.size()), full);
  EXPECT_EQ(formatProgressLine("x", 0, 0, "u", 1.0, true).substr(0, full.size()), full);
}

TEST(Progress, SilentWhenDisabledEvenUnderManyThreads) {
  testing::internal::CaptureStderr();
  {
    Progress progress("render", 8000, "tiles", /*enabled=*/false);
    std::vector<std::thread> workers;
    for (int t = 0; t < 8; ++t) {
      workers.emplace_back([&progress] {
        for (int i = 0; i < 1000; ++i) progress.advance();
      });
    }
    for (std::thread& w : workers) w.join();
    progress.finish();
    progress.finish();  // a second finish is harmless
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, SilentWhenStderrIsNotATerminal) {
  // Under ctest stderr is a pipe or a file; the bar must not litter logs.
  if (Progress::stderrIsTerminal()) GTEST_SKIP() << "stderr is a terminal here";
  testing::internal::CaptureStderr();
  {
    Progress progress("render", 10, "tiles");
    progress.advance(10);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace penumbra
