#include "raytrace/checkpoint.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include <fmt/format.h>

#include "engine/atomic_file.h"
#include "raytrace/render_metadata.h"

namespace penumbra {

namespace {

static_assert(std::endian::native == std::endian::little, "the payload is the sums' bytes as they lie in memory");

constexpr std::string_view kMagic = "penumbra render checkpoint\n";

std::uint64_t fnv1a(std::span<const unsigned char> bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char b : bytes) {
    hash ^= std::uint64_t(b);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

/// A value on one header line: backslashes and newlines escaped.
std::string escaped(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else out += c;
  }
  return out;
}

std::string unescaped(std::string_view value) {
  std::string out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (value[i] == '\\' && i + 1 < value.size()) {
      ++i;
      out += value[i] == 'n' ? '\n' : value[i];
    } else {
      out += value[i];
    }
  }
  return out;
}

class Writer {
 public:
  template <class T>
  void put(T value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put(std::span<const std::byte> array) {
    put(std::uint64_t(array.size()));
    const auto* p = reinterpret_cast<const unsigned char*>(array.data());
    bytes_.insert(bytes_.end(), p, p + array.size());
  }
  std::vector<unsigned char>& bytes() { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

/// Reads the payload, every read bounded by its end.
class Reader {
 public:
  explicit Reader(std::span<const unsigned char> bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& value) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  /// An array whose size the caller knows: the file must hold exactly that many bytes.
  bool get(std::span<std::byte> array) {
    std::uint64_t size = 0;
    if (!get(size) || size != array.size() || bytes_.size() - at_ < size) return false;
    if (size > 0) std::memcpy(array.data(), bytes_.data() + at_, size);
    at_ += size;
    return true;
  }
  bool atEnd() const { return at_ == bytes_.size(); }

 private:
  std::span<const unsigned char> bytes_;
  std::size_t at_ = 0;
};

void putRect(Writer& w, const TileRect& r) {
  w.put(std::int32_t(r.x0));
  w.put(std::int32_t(r.y0));
  w.put(std::int32_t(r.x1));
  w.put(std::int32_t(r.y1));
}

bool getRect(Reader& r, TileRect& rect) {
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
  return std::filesystem::path(image.string() + ".penumbra-checkpoint");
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
  const auto find = [](const RenderIdentity& id, const std::string& key) -> const std::string* {
    for (const auto& [k, v] : id)
      if (k == key) return &v;
    return nullptr;
  };
  std::vector<std::string> differences;
  const auto compare = [&](const std::string& key) {
    const std::string* a = find(checkpoint, key);
    const std::string* b = find(now, key);
    if (a && b && *a == *b) return;
    differences.push_back(fmt::format("{}: the checkpoint's is '{}', this command's '{}'", key, a ? *a : "(none)",
                                      b ? *b : "(none)"));
  };
  for (const auto& [key, value] : checkpoint) compare(key);
  for (const auto& [key, value] : now)
    if (!find(checkpoint, key)) compare(key);
  if (differences.empty()) return {};
  std::string message = "the checkpoint is of another render, so it cannot be continued here; ";
  for (std::size_t i = 0; i < differences.size(); ++i) message += (i ? "; " : "") + differences[i];
  return Error{message + ". Give the scene and the flags of the interrupted render (its command line is in the "
                         "partial image's metadata, penumbra:command_line), or render again without --resume"};
}

Status writeCheckpoint(const std::filesystem::path& file, const RenderCheckpoint& checkpoint) {
  const RenderState& state = checkpoint.state;
  Writer payload;
  for (const TileSums& tile : state.tiles) {
    putRect(payload, tile.buffer.film.rect());
    payload.put(std::uint32_t(tile.samplesDone));
    payload.put(std::uint64_t(tile.buffer.film.rejectedSamples()));
    for (std::span<const std::byte> array : tile.buffer.film.sumBytes()) payload.put(array);
    for (std::span<const std::byte> array : tile.aov.sumBytes()) payload.put(array);
  }
  std::string header(kMagic);
  header += fmt::format("version {}\n", kCheckpointVersion);
  for (const auto& [key, value] : checkpoint.identity) header += fmt::format("identity {} {}\n", key, escaped(value));
  const TileRect& w = state.window;
  header += fmt::format("window {} {} {} {}\n", w.x0, w.y0, w.x1, w.y1);
  header += fmt::format("spp {}\naovs {}\ntiles {}\npayload {}\nend\n", state.samplesPerPixel, int(state.aovs.bits()),
                        state.tiles.size(), payload.bytes().size());
  std::vector<unsigned char> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), payload.bytes().begin(), payload.bytes().end());
  const std::uint64_t hash = fnv1a(bytes);
  const auto* h = reinterpret_cast<const unsigned char*>(&hash);
  bytes.insert(bytes.end(), h, h + sizeof(hash));
  return writeBytesAtomically(file, bytes);
}

Result<RenderCheckpoint> readCheckpoint(const std::filesystem::path& file) {
  const std::string name = file.string();
  const auto refuse = [&](const std::string& why) {
    return Error{fmt::format("--resume '{}': {}", name, why)};
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return refuse("no such checkpoint file");
  std::ifstream in(file, std::ios::binary);
  if (!in) return refuse("cannot be read");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (text.substr(0, kMagic.size()) != kMagic)
    return refuse("not a penumbra render checkpoint (a render stopped early writes one beside its image, "
                  "IMAGE.penumbra-checkpoint)");
  const std::size_t end = text.find("\nend\n");
  const std::string corrupt = "the checkpoint is truncated or corrupt; render again without --resume";
  if (end == std::string_view::npos) return refuse(corrupt + " (its header has no end)");
  const std::size_t headerSize = end + 5;

  RenderCheckpoint checkpoint;
  RenderState& state = checkpoint.state;
  std::uint32_t version = 0;
  std::uint64_t tiles = 0, payloadSize = 0;
  bool haveWindow = false, haveSpp = false, haveAovs = false, haveTiles = false, havePayload = false;
  std::istringstream lines(std::string(text.substr(kMagic.size(), headerSize - kMagic.size())));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "version") {
      fields >> version;
      if (version != kCheckpointVersion)
        return refuse(fmt::format("the checkpoint is of format version {}; this penumbra reads version {}; render "
                                  "again without --resume",
                                  version, kCheckpointVersion));
    } else if (key == "identity") {
      std::string id;
      fields >> id;
      std::string value;
      std::getline(fields, value);
      if (!value.empty() && value.front() == ' ') value.erase(0, 1);
      checkpoint.identity.emplace_back(id, unescaped(value));
    } else if (key == "window") {
      haveWindow = bool(fields >> state.window.x0 >> state.window.y0 >> state.window.x1 >> state.window.y1);
    } else if (key == "spp") {
      haveSpp = bool(fields >> state.samplesPerPixel);
    } else if (key == "aovs") {
      int bits = 0;
      haveAovs = bool(fields >> bits) && bits >= 0 && bits < 256;
      state.aovs = AovSet::fromBits(std::uint8_t(bits));
    } else if (key == "tiles") {
      haveTiles = bool(fields >> tiles);
    } else if (key == "payload") {
      havePayload = bool(fields >> payloadSize);
    } else if (key != "end") {
      return refuse(corrupt + fmt::format(" (an unknown header line '{}')", line.substr(0, 60)));
    }
  }
  if (version == 0) return refuse(corrupt + " (its header has no version)");
  if (!haveWindow || !haveSpp || !haveAovs || !haveTiles || !havePayload)
    return refuse(corrupt + " (its header lacks the window, the samples, the AOVs, the tiles or the payload size)");
  const std::uint64_t expected = std::uint64_t(headerSize) + payloadSize + sizeof(std::uint64_t);
  if (payloadSize > bytes.size() || bytes.size() != expected)
    return refuse(fmt::format("the checkpoint is truncated or corrupt: it has {} bytes, its header declares {}; render "
                              "again without --resume",
                              bytes.size(), expected));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
  if (fnv1a(std::span(bytes).first(bytes.size() - sizeof(stored))) != stored)
    return refuse(corrupt + " (its checksum does not match its content)");

  // The checksum vouches for the bytes, not for the writer: every size is still checked.
  Reader payload{std::span<const unsigned char>(bytes).subspan(headerSize, payloadSize)};
  if (tiles > payloadSize) return refuse(corrupt + " (more tiles than bytes)");
  state.tiles.resize(tiles);
  for (TileSums& tile : state.tiles) {
    TileRect rect;
    std::uint32_t done = 0;
    std::uint64_t rejected = 0;
    if (!getRect(payload, rect) || !plausible(rect) || !payload.get(done) || !payload.get(rejected))
      return refuse(corrupt + " (a tile's rectangle or counts)");
    tile.reset(rect, state.aovs);
    tile.samplesDone = done;
    tile.buffer.film.setRejectedSamples(rejected);
    for (std::span<std::byte> array : tile.buffer.film.sumBytes())
      if (!payload.get(array)) return refuse(corrupt + " (a tile's film sums)");
    for (std::span<std::byte> array : tile.aov.sumBytes())
      if (!payload.get(array)) return refuse(corrupt + " (a tile's AOV sums)");
  }
  if (!payload.atEnd()) return refuse(corrupt + " (bytes after the last tile)");
  return checkpoint;
}

}  // namespace penumbra
