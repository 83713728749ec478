#include "engine/log.h"

#include <gtest/gtest.h>

#include "engine/diagnostics.h"

namespace penumbra {
namespace {

// Messages go through the engine's own code (Diagnostics prints through the
// logger), so the test sees exactly what a run of the program prints.
TEST(Log, PlainLinesOnStderr) {
  initLogging(false);
  Diagnostics diagnostics;
  diagnostics.warn("zero-area", "dropped zero-area triangles");
  diagnostics.warn("zero-area", "dropped zero-area triangles");
  testing::internal::CaptureStderr();
  diagnostics.flush();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: dropped zero-area triangles (2 times)\n");
}

TEST(Log, InitialisingTwiceKeepsOneLogger) {
  initLogging(true);
  initLogging(false);
  Diagnostics diagnostics;
  diagnostics.warn("k", "once");
  testing::internal::CaptureStderr();
  diagnostics.flush();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: once\n");
}

}  // namespace
}  // namespace penumbra
