#include "tools/penumbra/cli_support.h"

#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "engine/atomic_file.h"
#include "engine/image_io.h"

namespace penumbra::cli {
namespace {

std::string& storedCommandLine() {
  static std::string line;
  return line;
}

/// A shell would take the argument back as it is.
std::string quotedForShell(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

Status checkExtension(const OutputFile& f) {
  std::error_code ec;
  if (f.path.back() == '/' || std::filesystem::is_directory(f.path, ec))
    return Error{fmt::format("{} {}: that is a folder; give a file name in it", f.flag, f.path)};
  const std::string extension = std::filesystem::path(f.path).extension().string();
  if (f.kind == OutputKind::Image) {
    if (Status s = checkImageFileName(f.path); !s) return Error{fmt::format("{}: {}", f.flag, s.message())};
    return {};
  }
  const char* wanted = f.kind == OutputKind::Json ? ".json" : ".csv";
  if (extension != wanted)
    return Error{fmt::format("{} {}: the file is {}, so its name should end in {}", f.flag, f.path,
                             f.kind == OutputKind::Json ? "JSON" : "CSV", wanted)};
  return {};
}

}  // namespace

CLI::Validator within(const IntLimit& limit) {
  return CLI::Validator(
      [limit](std::string& text) -> std::string {
        std::int64_t value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec != std::errc() || end != text.data() + text.size())
          return fmt::format("\"{}\" is not an integer; {}", text, outOfRange(limit, limit.max + 1));
        const std::string why = outOfRange(limit, value);
        return why.empty() ? why : fmt::format("{} is out of range: {}", text, why);
      },
      "", "");
}

CLI::Validator within(const RealLimit& limit) {
  return CLI::Validator(
      [limit](std::string& text) -> std::string {
        double value = 0.0;
        try {
          std::size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) throw std::invalid_argument(text);
        } catch (const std::exception&) {
          return fmt::format("\"{}\" is not a number; {}", text, outOfRange(limit, std::nan("")));
        }
        const std::string why = outOfRange(limit, value);
        return why.empty() ? why : fmt::format("{} is out of range: {}", text, why);
      },
      "", "");
}

void addSceneOptions(CLI::App& command, SceneArgs& args) {
  command.add_option("scene", args.file, "Scene file (penumbra/1 JSON)")->required()->check(CLI::ExistingFile);
  command
      .add_option("--set", args.sets,
                  "Change a scene key before the scene is read: KEY=VALUE with KEY a dotted path "
                  "(camera.fov_y=30, render.max_depth=4, objects.0.material=red), VALUE as JSON or as a plain "
                  "string; repeatable, applied in order")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command.add_option("--resolution", args.resolution, "Image size, overriding camera.resolution")->type_name("WxH");
}

Result<Scene> loadScene(const SceneArgs& args, Diagnostics& diagnostics) {
  std::vector<SceneOverride> overrides;
  if (!args.resolution.empty()) {
    int width = 0, height = 0;
    char x = 0, rest = 0;
    if (std::sscanf(args.resolution.c_str(), "%d%c%d%c", &width, &x, &height, &rest) != 3 || (x != 'x' && x != 'X'))
      return Error{fmt::format("--resolution {}: expected WIDTHxHEIGHT in pixels, e.g. 640x480", args.resolution)};
    overrides.push_back({"camera.resolution", fmt::format("[{}, {}]", width, height),
                         fmt::format("--resolution {}", args.resolution)});
  }
  for (const std::string& set : args.sets) {
    Result<SceneOverride> parsed = parseSceneOverride(set, fmt::format("--set {}", set));
    if (!parsed) return parsed.error();
    overrides.push_back(std::move(parsed.value()));
  }
  return penumbra::loadScene(args.file, diagnostics, overrides);
}

Status checkOutputs(const std::vector<OutputFile>& files) {
  std::set<std::filesystem::path> seen;
  for (const OutputFile& f : files) {
    if (f.path.empty()) continue;
    if (Status s = checkExtension(f); !s) return s;
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(f.path, ec);
    if (!seen.insert(ec ? std::filesystem::path(f.path) : canonical).second)
      return Error{fmt::format("{} {}: another output flag names the same file; give each output its own name",
                               f.flag, f.path)};
    if (Status s = prepareAtomicTarget(f.path); !s) return Error{fmt::format("{}: {}", f.flag, s.message())};
  }
  return {};
}

void rememberCommandLine(int argc, char** argv) {
  std::string& line = storedCommandLine();
  line.clear();
  for (int i = 0; i < argc; ++i) line += (i > 0 ? " " : "") + quotedForShell(i == 0 ? "penumbra" : argv[i]);
}

const std::string& commandLine() { return storedCommandLine(); }

std::string fileHash(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    hash ^= std::uint64_t(static_cast<unsigned char>(*it));
    hash *= 0x100000001b3ull;
  }
  return fmt::format("fnv1a64:{:016x}", hash);
}

}  // namespace penumbra::cli
