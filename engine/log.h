#pragma once
// The one place that decides how messages look: everything goes to standard
// error as "penumbra: warning: ...", with no colour and no timestamp, so
// that a script's log and a terminal read the same.
namespace penumbra {

/// Installs the stderr logger as spdlog's default; `verbose` shows debug
/// messages too. Calling it again only changes the level.
void initLogging(bool verbose);

}  // namespace penumbra
