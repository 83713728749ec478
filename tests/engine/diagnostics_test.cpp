#include "engine/diagnostics.h"

#include <gtest/gtest.h>

#include "engine/log.h"
#include "engine/terminal_line.h"

namespace penumbra {
namespace {

TEST(Diagnostics, AsTheyArisePrintsAKindsFirstWarningAtOnce) {
  initLogging(false);
  Diagnostics diagnostics(Diagnostics::Reporting::AsTheyArise);
  testing::internal::CaptureStderr();
  diagnostics.warn("zero-area", "dropped zero-area triangles from a.ply");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: dropped zero-area triangles from a.ply\n");

  // Repeats and other kinds: only a new kind prints.
  testing::internal::CaptureStderr();
  diagnostics.warn("zero-area", "dropped zero-area triangles from b.ply");
  diagnostics.warn("zero-area", "dropped zero-area triangles from c.ply");
  diagnostics.warn("no-light", "the scene has no light");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: the scene has no light\n");

  // Counting is as in the default mode.
  EXPECT_EQ(diagnostics.count("zero-area"), 3u);
  EXPECT_EQ(diagnostics.total(), 4u);
  EXPECT_EQ(diagnostics.summary(), (std::vector<std::string>{"dropped zero-area triangles from a.ply (3 times)",
                                                             "the scene has no light"}));

  // flush() adds what the first lines could not say: the repeat counts.
  testing::internal::CaptureStderr();
  diagnostics.flush();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: dropped zero-area triangles from a.ply (3 times)\n");
  EXPECT_EQ(diagnostics.total(), 0u);
}

TEST(Diagnostics, AtFlushModeIsTheDefaultAndWaits) {
  initLogging(false);
  Diagnostics diagnostics;
  testing::internal::CaptureStderr();
  diagnostics.warn("k", "once");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  testing::internal::CaptureStderr();
  diagnostics.flush();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: once\n");
}

TEST(Diagnostics, AWarningDuringAProgressLineIsWrittenAboveIt) {
  initLogging(false);
  Diagnostics diagnostics(Diagnostics::Reporting::AsTheyArise);
  testing::internal::CaptureStderr();
  drawTransientLine("solve  iteration 3");
  diagnostics.warn("k", "mid-solve");
  abandonTransientLine();
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "\rsolve  iteration 3\x1b[K\r\x1b[Kpenumbra: warning: mid-solve\n\rsolve  iteration 3\x1b[K\n");
}

}  // namespace
}  // namespace penumbra
