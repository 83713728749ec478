#pragma once
// What the subcommands share: exit codes, flags checked against the settings
// table, the scene's command-line overrides, and output files checked before
// any work starts.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "engine/scene_loader.h"
#include "engine/setting_names.h"
#include "engine/settings_limits.h"
#include "engine/status.h"

namespace penumbra::cli {

/// The program's exit statuses (docs/cli.md).
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitBadInput = 1;     // a scene, a flag's value or a path that cannot be used
inline constexpr int kExitUsage = 2;        // an unknown subcommand or flag, a missing argument
inline constexpr int kExitInterrupted = 130;  // Ctrl-C or SIGTERM; what was done is written, marked partial

/// Refuses a flag's value outside its entry of engine/settings_limits.h, with the entry's words.
CLI::Validator within(const IntLimit& limit);
CLI::Validator within(const RealLimit& limit);

/// Refuses a name outside an enumerated setting's table (engine/setting_names.h).
template <class Enum>
CLI::Validator oneOf() {
  const auto names = settingNames<Enum>();
  return CLI::IsMember(std::vector<std::string>(names.begin(), names.end()));
}
/// The value of a flag that oneOf<Enum>() checked.
template <class Enum>
Enum parseChecked(const std::string& name) {
  return *parseSetting<Enum>(name);
}

/// The scene file and the flags that change it before it is read.
struct SceneArgs {
  std::string file;
  std::vector<std::string> sets;  // --set KEY=VALUE, in order
  std::string resolution;         // --resolution WxH
};
void addSceneOptions(CLI::App& command, SceneArgs& args);
/// Loads the scene with its overrides; warnings go to `diagnostics`.
Result<Scene> loadScene(const SceneArgs& args, Diagnostics& diagnostics);

enum class OutputKind { Image, Json, Csv };
struct OutputFile {
  std::string path;  // empty: not asked for
  std::string flag;  // "-o", "--stats", for messages
  OutputKind kind;
};
/// Each file's extension, folder (made when missing) and writability, and
/// that no two flags name the same file.
Status checkOutputs(const std::vector<OutputFile>& files);

/// The program's arguments as typed, for the image's metadata.
void rememberCommandLine(int argc, char** argv);
const std::string& commandLine();
/// A 64-bit FNV-1a hash of the file's bytes, in hex: which scene text made an image.
std::string fileHash(const std::string& file);

}  // namespace penumbra::cli
