#include "engine/status_line.h"

#include <gtest/gtest.h>

#include "engine/progress.h"

namespace penumbra {
namespace {

TEST(StatusLine, LineShowsLabelStatusAndTimeSoFar) {
  EXPECT_EQ(formatStatusLine("solve", "iteration 37, residual 3.2e-05 -> 1e-04", 12.4, false),
            "solve  iteration 37, residual 3.2e-05 -> 1e-04  0:12");
  EXPECT_EQ(formatStatusLine("solve", "iteration 2", 3725.0, false), "solve  iteration 2  1:02:05");
}

TEST(StatusLine, FinalLineShowsTheTimeTaken) {
  EXPECT_EQ(formatStatusLine("solve", "iteration 52, residual 8.1e-05 -> 1e-04", 3.44, true),
            "solve  iteration 52, residual 8.1e-05 -> 1e-04  done in 3.4 s");
  EXPECT_EQ(formatStatusLine("solve", "iteration 9", 75.0, true), "solve  iteration 9  done in 1:15");
}

TEST(StatusLine, SilentWhenDisabled) {
  testing::internal::CaptureStderr();
  {
    StatusLine line("solve", /*enabled=*/false);
    for (int i = 0; i < 100; ++i) line.update("iteration " + std::to_string(i));
    line.finish();
    line.finish();  // a second finish is harmless
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(StatusLine, SilentWhenStderrIsNotATerminal) {
  if (Progress::stderrIsTerminal()) GTEST_SKIP() << "stderr is a terminal here";
  testing::internal::CaptureStderr();
  {
    StatusLine line("solve");
    line.update("iteration 1");
    line.finish();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace penumbra
