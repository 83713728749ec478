#include "raytrace/checkpoint.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "engine/checkpoint_file.h"
#include "raytrace/render_metadata.h"

namespace penumbra {

namespace {

static_assert(std::endian::native == std::endian::little, "the payload is the sums' bytes as they lie in memory");

constexpr std::string_view kKind = "render";
constexpr std::string_view kFix = "render again without --resume";

/// A sum array: its byte count, then its bytes.
void putArray(PayloadWriter& w, std::span<const std::byte> array) {
  w.put(std::uint64_t(array.size()));
  w.putArray(array);
}

/// An array whose size the caller knows: the file must hold exactly that many bytes.
bool getArray(PayloadReader& r, std::span<std::byte> array) {
  std::uint64_t size = 0;
  return r.get(size) && size == array.size() && r.getArray(array);
}

void putRect(PayloadWriter& w, const TileRect& r) {
  w.put(std::int32_t(r.x0));
  w.put(std::int32_t(r.y0));
  w.put(std::int32_t(r.x1));
  w.put(std::int32_t(r.y1));
}

bool getRect(PayloadReader& r, TileRect& rect) {
  std::int32_t v[4];
  for (std::int32_t& x : v)
    if (!r.get(x)) return false;
  rect = {v[0], v[1], v[2], v[3]};
  return true;
}

/// The most pixels one tile may claim, so that a corrupt rectangle cannot ask
/// for an allocation the file could never fill (the renderer's tiles are 16 x 16).
constexpr std::int64_t kMaxTilePixels = 1 << 20;

bool plausible(const TileRect& r) {
  return r.x0 >= 0 && r.y0 >= 0 && r.x1 > r.x0 && r.y1 > r.y0 &&
         std::int64_t(r.x1 - r.x0) * std::int64_t(r.y1 - r.y0) <= kMaxTilePixels;
}

}  // namespace

std::filesystem::path checkpointFileFor(const std::filesystem::path& image) {
  return checkpointBeside(image);
}

RenderIdentity renderIdentity(const Scene& scene, const RenderOptions& options) {
  const ImageMetadata meta = renderMetadata(scene, options, RenderOutput{});
  RenderIdentity id;
  id.emplace_back("integrator", meta.integrator);
  id.emplace_back("seed", std::to_string(meta.seed));
  for (const auto& [key, value] : meta.attributes) {
    const std::string name = key.rfind("penumbra:", 0) == 0 ? key.substr(9) : key;
    // Only the display uses these; a render may continue with others.
    if (name == "exposure" || name == "tone_map") continue;
    id.emplace_back(name, value);
  }
  if (!options.crop) id.emplace_back("crop", "none");
  std::string aovs;
  for (const ImageLayer& layer : makeAovLayers(options.aovs, 0, 0)) aovs += (aovs.empty() ? "" : ",") + layer.name;
  id.emplace_back("aov", aovs.empty() ? "none" : aovs);
  return id;
}

Status checkSameRender(const RenderIdentity& checkpoint, const RenderIdentity& now) {
  return compareIdentities(checkpoint, now, "render",
                           "Give the scene and the flags of the interrupted render (its command line is in the "
                           "partial image's metadata, penumbra:command_line), or render again without --resume");
}

Status writeCheckpoint(const std::filesystem::path& file, const RenderCheckpoint& checkpoint) {
  const RenderState& state = checkpoint.state;
  PayloadWriter payload;
  for (const TileSums& tile : state.tiles) {
    putRect(payload, tile.buffer.film.rect());
    payload.put(std::uint32_t(tile.samplesDone));
    payload.put(std::uint64_t(tile.buffer.film.rejectedSamples()));
    for (std::span<const std::byte> array : tile.buffer.film.sumBytes()) putArray(payload, array);
    for (std::span<const std::byte> array : tile.aov.sumBytes()) putArray(payload, array);
  }
  CheckpointFile out;
  out.identity = checkpoint.identity;
  const TileRect& w = state.window;
  out.fields = {{"window", fmt::format("{} {} {} {}", w.x0, w.y0, w.x1, w.y1)},
                {"spp", std::to_string(state.samplesPerPixel)},
                {"aovs", std::to_string(int(state.aovs.bits()))},
                {"tiles", std::to_string(state.tiles.size())}};
  out.payload = payload.take();
  return writeCheckpointFile(file, kKind, kCheckpointVersion, out);
}

Result<RenderCheckpoint> readCheckpoint(const std::filesystem::path& file) {
  Result<CheckpointFile> read = readCheckpointFile(file, kKind, kCheckpointVersion, kFix);
  if (!read) return Error{"--resume " + read.error().message};
  const CheckpointFile& in = read.value();
  const auto refuse = [&](const std::string& why) {
    return Error{fmt::format("--resume '{}': the checkpoint is truncated or corrupt ({}); {}", file.string(), why,
                             kFix)};
  };
  RenderCheckpoint checkpoint;
  checkpoint.identity = in.identity;
  RenderState& state = checkpoint.state;
  std::uint64_t tiles = 0;
  int bits = -1;
  const auto parse = [&](std::string_view key, auto&... values) {
    const std::string* text = in.field(key);
    if (!text) return false;
    std::istringstream fields(*text);
    return bool((fields >> ... >> values));
  };
  if (!parse("window", state.window.x0, state.window.y0, state.window.x1, state.window.y1) ||
      !parse("spp", state.samplesPerPixel) || !parse("aovs", bits) || bits < 0 || bits >= 256 ||
      !parse("tiles", tiles))
    return refuse("its header lacks the window, the samples, the AOVs or the tiles");
  for (const auto& [key, value] : in.fields)
    if (key != "window" && key != "spp" && key != "aovs" && key != "tiles")
      return refuse(fmt::format("an unknown header line '{}'", key.substr(0, 60)));
  state.aovs = AovSet::fromBits(std::uint8_t(bits));

  // The checksum vouches for the bytes, not for the writer: every size is still checked.
  PayloadReader payload{in.payload};
  if (tiles > in.payload.size()) return refuse("more tiles than bytes");
  state.tiles.resize(tiles);
  for (TileSums& tile : state.tiles) {
    TileRect rect;
    std::uint32_t done = 0;
    std::uint64_t rejected = 0;
    if (!getRect(payload, rect) || !plausible(rect) || !payload.get(done) || !payload.get(rejected))
      return refuse("a tile's rectangle or counts");
    tile.reset(rect, state.aovs);
    tile.samplesDone = done;
    tile.buffer.film.setRejectedSamples(rejected);
    for (std::span<std::byte> array : tile.buffer.film.sumBytes())
      if (!getArray(payload, array)) return refuse("a tile's film sums");
    for (std::span<std::byte> array : tile.aov.sumBytes())
      if (!getArray(payload, array)) return refuse("a tile's AOV sums");
  }
  if (!payload.atEnd()) return refuse("bytes after the last tile");
  return checkpoint;
}

}  // namespace penumbra
