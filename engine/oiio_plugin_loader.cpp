// Finds and loads the OpenImageIO plugin once, on first use, and forwards
// the codec calls to it (engine/oiio_plugin.h says why it is a plugin).
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/oiio_plugin.h"

namespace penumbra::image_codecs {
namespace {

struct LoadedPlugin {
  const OiioPluginTable* table = nullptr;
  std::string problem;  // why there is no table
};

#if PENUMBRA_HAS_OPENIMAGEIO

/// The folder of the binary that holds this code (the executable, or the
/// shared library the engine is linked into), and the executable's.
std::vector<std::filesystem::path> binaryFolders() {
  std::vector<std::filesystem::path> folders;
  std::error_code ec;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&binaryFolders), &info) && info.dli_fname && *info.dli_fname) {
    const std::filesystem::path self = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec) folders.push_back(self.parent_path());
  }
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (!ec && (folders.empty() || folders.front() != exe.parent_path())) folders.push_back(exe.parent_path());
  return folders;
}

/// Where the plugin may be, most specific first: the environment, then
/// LIBDIR/penumbra/ beside or above the binary holding this code. The build
/// tree puts it where an install does (PREFIX/LIBDIR/penumbra), so that the
/// one rule finds it from the build's and the installed library and programs
/// alike and no absolute path is compiled in: a library in PREFIX/LIBDIR has
/// it in penumbra/, a program in PREFIX/bin or a test in BUILD/tests/x two
/// levels up.
std::vector<std::string> candidatePaths() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("PENUMBRA_OIIO_PLUGIN"); env && *env) paths.emplace_back(env);
#ifdef PENUMBRA_OIIO_PLUGIN_NAME
  for (const std::filesystem::path& folder : binaryFolders()) {
    paths.push_back((folder / "penumbra" / PENUMBRA_OIIO_PLUGIN_NAME).string());
    for (const std::filesystem::path& up : {folder.parent_path(), folder.parent_path().parent_path()})
      paths.push_back((up / PENUMBRA_OIIO_PLUGIN_LIBDIR / "penumbra" / PENUMBRA_OIIO_PLUGIN_NAME).string());
  }
#endif
  return paths;
}
#endif

LoadedPlugin load() {
  LoadedPlugin plugin;
#if !PENUMBRA_HAS_OPENIMAGEIO
  plugin.problem = "this build has no OpenImageIO (PENUMBRA_OPENIMAGEIO=OFF)";
  return plugin;
#else
  std::string tried;
  for (const std::string& path : candidatePaths()) {
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += fmt::format("\n  {}: {}", path, ::dlerror());
      continue;
    }
    using Entry = const OiioPluginTable* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, "penumbra_oiio_plugin"));
    const OiioPluginTable* table = entry ? entry() : nullptr;
    if (!table || table->abi != kOiioPluginAbi) {
      tried += fmt::format("\n  {}: not a penumbra OpenImageIO plugin of this version", path);
      continue;
    }
    plugin.table = table;  // kept loaded for the life of the process
    return plugin;
  }
  plugin.problem = fmt::format("the OpenImageIO plugin (libpenumbra_oiio.so) could not be loaded; "
                               "set PENUMBRA_OIIO_PLUGIN to its path. Tried:{}",
                               tried.empty() ? std::string(" nothing") : tried);
  return plugin;
#endif
}

const LoadedPlugin& plugin() {
  static const LoadedPlugin loaded = load();  // thread-safe, once
  return loaded;
}

}  // namespace

bool haveOpenImageIO() { return plugin().table != nullptr; }

std::string openImageIOProblem() { return plugin().problem; }

Result<Bytes> encodeLinearWithOiio(FileFormat format, const Image& image, const ImageMetadata& metadata,
                                   bool halfFloat) {
  if (!haveOpenImageIO()) return Error{openImageIOProblem()};
  return plugin().table->encodeLinear(format, image, metadata, halfFloat);
}

Result<Bytes> encodeDisplayWithOiio(FileFormat format, int width, int height, int channels,
                                    const unsigned char* srgb, const ImageMetadata& metadata) {
  if (!haveOpenImageIO()) return Error{openImageIOProblem()};
  return plugin().table->encodeDisplay(format, width, height, channels, srgb, metadata);
}

Result<Image> decodeWithOiio(const std::filesystem::path& file) {
  if (!haveOpenImageIO()) return Error{openImageIOProblem()};
  return plugin().table->decode(file, &checkBufferFits);
}

}  // namespace penumbra::image_codecs
