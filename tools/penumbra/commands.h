#pragma once
// The subcommands of the `penumbra` program. Each registers its flags on the
// CLI11 app and runs by calling the library; none holds engine logic.
#include <CLI/CLI.hpp>

#include <functional>

namespace penumbra::cli {

/// What a subcommand leaves for main(): run it after parsing (with -v or
/// not), get the exit status (tools/penumbra/cli_support.h).
using Runner = std::function<int(bool verbose)>;

Runner addRenderCommand(CLI::App& app);
Runner addInfoCommand(CLI::App& app);
Runner addRadiosityCommand(CLI::App& app);

/// Prints "penumbra: error: <message>" once on stderr; returns kExitBadInput.
int reportError(const std::string& message);

}  // namespace penumbra::cli
