// penumbra: render scenes and solve radiosity from the command line.
// Everything here is argument parsing; the work is done by the libraries.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <string_view>
#include <vector>

#include "engine/log.h"
#include "tools/penumbra/cli_support.h"
#include "tools/penumbra/commands.h"

namespace {

/// CLI11 would answer a mistyped subcommand with "A subcommand is required";
/// the user deserves its name and the list.
std::vector<std::string> subcommandNames(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

int refuseUnknownSubcommand(CLI::App& app, std::string_view given) {
  const std::vector<std::string> names = subcommandNames(app);
  std::string nearest;
  for (const std::string& name : names)
    if (name.rfind(given.substr(0, 2), 0) == 0) nearest = name;
  fmt::print(stderr, "penumbra: error: unknown subcommand '{}'{}; the subcommands are {} (penumbra --help)\n", given,
             nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest), fmt::join(names, ", "));
  return penumbra::cli::kExitUsage;
}

/// Bad values are bad input (1); everything else CLI11 refuses is usage (2).
int reportParseError(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
  const bool badValue = dynamic_cast<const CLI::ValidationError*>(&e) || dynamic_cast<const CLI::ConversionError*>(&e);
  fmt::print(stderr, "penumbra: error: {}\n", e.what());
  if (!badValue) fmt::print(stderr, "penumbra: run with --help for the flags and their defaults\n");
  return badValue ? penumbra::cli::kExitBadInput : penumbra::cli::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Penumbra: a global-illumination engine (recursive ray tracing and radiosity)", "penumbra"};
  app.require_subcommand(1);
  app.fallthrough();  // -v after the subcommand too
  app.set_version_flag("--version", std::string("penumbra ") + PENUMBRA_VERSION);
  app.footer(
      "Exit status: 0 success, 1 bad input (a scene, a flag's value or a path), 2 usage (an unknown subcommand or "
      "flag), 130 interrupted (what was done is written, marked partial).");
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Print debug messages and the run's full figures");

  penumbra::cli::Runner render = penumbra::cli::addRenderCommand(app);
  penumbra::cli::Runner info = penumbra::cli::addInfoCommand(app);
  penumbra::cli::Runner radiosity = penumbra::cli::addRadiosityCommand(app);

  if (argc > 1 && argv[1][0] != '-') {
    const std::vector<std::string> names = subcommandNames(app);
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) return refuseUnknownSubcommand(app, argv[1]);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return reportParseError(app, e);
  }
  penumbra::initLogging(verbose);
  penumbra::cli::rememberCommandLine(argc, argv);
  if (app.got_subcommand("render")) return render(verbose);
  if (app.got_subcommand("info")) return info(verbose);
  if (app.got_subcommand("radiosity")) return radiosity(verbose);
  return penumbra::cli::kExitUsage;
}
