#include "engine/terminal_line.h"

#include <gtest/gtest.h>

#include <string>

namespace penumbra {
namespace {

// ESC[K clears to the end of the line; \r returns to its start.
const std::string kClear = "\x1b[K";

TEST(TerminalLine, MessagesWithoutADrawnLineAreWrittenAsTheyAre) {
  testing::internal::CaptureStderr();
  writeAboveTransientLine("penumbra: warning: plain\n");
  abandonTransientLine();  // nothing drawn: no stray newline
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "penumbra: warning: plain\n");
}

TEST(TerminalLine, AMessageClearsTheDrawnLineAndTheLineComesBackUnderIt) {
  testing::internal::CaptureStderr();
  drawTransientLine("form factors  [###...]  50%");
  writeAboveTransientLine("penumbra: warning: w\n");
  drawTransientLine("form factors  [######]  100%");
  finishTransientLine("form factors  [######]  100%  done in 2.0 s");
  writeAboveTransientLine("after\n");
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "\rform factors  [###...]  50%" + kClear +                  // the bar
                "\r" + kClear + "penumbra: warning: w\n" +              // cleared, the message on a line of its own
                "\rform factors  [###...]  50%" + kClear +              // the bar again, under it
                "\rform factors  [######]  100%" + kClear +             //
                "\rform factors  [######]  100%  done in 2.0 s" + kClear + "\n" +  // the last state stays
                "after\n");                                             // nothing left to clear
}

TEST(TerminalLine, AnAbandonedLineIsEndedSoTheNextMessageStartsFresh) {
  testing::internal::CaptureStderr();
  drawTransientLine("solve  iteration 3");
  abandonTransientLine();
  writeAboveTransientLine("penumbra: error: x\n");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "\rsolve  iteration 3" + kClear + "\npenumbra: error: x\n");
}

}  // namespace
}  // namespace penumbra
