#pragma once
// The line at the foot of a terminal that progress displays redraw in place
// (engine/progress.h, engine/status_line.h), and the rule that keeps their
// company readable: a message written while such a line is drawn clears it
// first, then the line is drawn again under the message. Without that, a
// warning would be glued to the end of a half-drawn bar. The logger writes
// through here (engine/log.cpp), so every warning and error message does.
//
// These write to stderr whatever it is; whether to draw at all (only on a
// terminal) is the displays' decision.
#include <string_view>

namespace penumbra {

/// Draws `text` over the transient line, in place.
void drawTransientLine(std::string_view text);
/// Draws `text` one last time and ends the line: it stays on screen, and
/// later output goes below it.
void finishTransientLine(std::string_view text);
/// Ends a drawn line as it stands, for work abandoned before it finished, so
/// the message that follows starts a line of its own. Nothing when none is drawn.
void abandonTransientLine();
/// Writes whole lines of `text` to stderr, above the transient line if one is drawn.
void writeAboveTransientLine(std::string_view text);

}  // namespace penumbra
