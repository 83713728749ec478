// penumbra: render scenes and (later) solve radiosity from the command line.
// Everything here is argument parsing; the work is done by the libraries.
#include <spdlog/spdlog.h>

#include "engine/log.h"
#include "tools/penumbra/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"Penumbra: a global-illumination engine (recursive ray tracing and radiosity)", "penumbra"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("penumbra ") + PENUMBRA_VERSION);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Print debug messages");

  penumbra::cli::Runner render = penumbra::cli::addRenderCommand(app);
  penumbra::cli::Runner info = penumbra::cli::addInfoCommand(app);
  penumbra::cli::Runner radiosity = penumbra::cli::addRadiosityCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  penumbra::initLogging(verbose);
  if (app.got_subcommand("render")) return render();
  if (app.got_subcommand("info")) return info();
  if (app.got_subcommand("radiosity")) return radiosity();
  return 2;
}
