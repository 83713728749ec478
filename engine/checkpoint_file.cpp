#include "engine/checkpoint_file.h"

#include <bit>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>

#include "engine/atomic_file.h"

namespace penumbra {

namespace {

static_assert(std::endian::native == std::endian::little, "payloads are values' bytes as they lie in memory");

std::string magicOf(std::string_view kind) { return fmt::format("penumbra {} checkpoint\n", kind); }

/// A value on one header line: backslashes and newlines escaped.
std::string escaped(std::string_view value) {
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

/// "KEY VALUE" split at the first space; the value may hold spaces.
std::pair<std::string, std::string> splitLine(const std::string& line) {
  const std::size_t space = line.find(' ');
  if (space == std::string::npos) return {line, ""};
  return {line.substr(0, space), line.substr(space + 1)};
}

}  // namespace

const std::string* CheckpointFile::field(std::string_view key) const {
  for (const auto& [k, v] : fields)
    if (k == key) return &v;
  return nullptr;
}

std::filesystem::path checkpointBeside(const std::filesystem::path& output) {
  return std::filesystem::path(output.string() + ".penumbra-checkpoint");
}

std::uint64_t fnv1a(std::span<const unsigned char> bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char b : bytes) {
    hash ^= std::uint64_t(b);
    hash *= 0x100000001b3ull;
  }
  return hash;
}

Status writeCheckpointFile(const std::filesystem::path& file, std::string_view kind, std::uint32_t version,
                           const CheckpointFile& checkpoint) {
  std::string header = magicOf(kind);
  header += fmt::format("version {}\n", version);
  for (const auto& [key, value] : checkpoint.identity) header += fmt::format("identity {} {}\n", key, escaped(value));
  for (const auto& [key, value] : checkpoint.fields) header += fmt::format("{} {}\n", key, escaped(value));
  header += fmt::format("payload {}\nend\n", checkpoint.payload.size());
  std::vector<unsigned char> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), checkpoint.payload.begin(), checkpoint.payload.end());
  const std::uint64_t hash = fnv1a(bytes);
  const auto* h = reinterpret_cast<const unsigned char*>(&hash);
  bytes.insert(bytes.end(), h, h + sizeof(hash));
  return writeBytesAtomically(file, bytes);
}

Result<CheckpointFile> readCheckpointFile(const std::filesystem::path& file, std::string_view kind,
                                          std::uint32_t version, std::string_view fix) {
  const std::string name = file.string();
  const auto refuse = [&](const std::string& why) { return Error{fmt::format("'{}': {}; {}", name, why, fix)}; };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return refuse("no such checkpoint file");
  std::ifstream in(file, std::ios::binary);
  if (!in) return refuse("the file cannot be read");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const std::string magic = magicOf(kind);
  if (text.substr(0, magic.size()) != magic) {
    // Another kind's checkpoint says whose it is.
    if (text.substr(0, 9) == "penumbra " && text.find(" checkpoint\n") != std::string_view::npos &&
        text.find(" checkpoint\n") < 40)
      return refuse(fmt::format("it is a checkpoint of 'penumbra {}', not of 'penumbra {}'",
                                text.substr(9, text.find(" checkpoint\n") - 9), kind));
    return refuse(fmt::format("not a penumbra {} checkpoint", kind));
  }
  const std::size_t end = text.find("\nend\n");
  const std::string corrupt = "the checkpoint is truncated or corrupt";
  if (end == std::string_view::npos) return refuse(corrupt + " (its header has no end)");
  const std::size_t headerSize = end + 5;

  CheckpointFile checkpoint;
  std::uint32_t found = 0;
  bool haveVersion = false, havePayload = false;
  std::uint64_t payloadSize = 0;
  std::istringstream lines(std::string(text.substr(magic.size(), headerSize - magic.size())));
  for (std::string line; std::getline(lines, line);) {
    auto [key, value] = splitLine(line);
    if (key == "version") {
      haveVersion = bool(std::istringstream(value) >> found);
      if (haveVersion && found != version)
        return refuse(fmt::format("the checkpoint is of format version {}; this penumbra reads version {}", found,
                                  version));
    } else if (key == "identity") {
      auto [id, v] = splitLine(value);
      checkpoint.identity.emplace_back(id, unescaped(v));
    } else if (key == "payload") {
      havePayload = bool(std::istringstream(value) >> payloadSize);
    } else if (key == "end") {
      break;
    } else if (!key.empty()) {
      checkpoint.fields.emplace_back(key, unescaped(value));
    }
  }
  if (!haveVersion) return refuse(corrupt + " (its header has no version)");
  if (!havePayload) return refuse(corrupt + " (its header has no payload size)");
  const std::uint64_t expected = std::uint64_t(headerSize) + payloadSize + sizeof(std::uint64_t);
  if (payloadSize > bytes.size() || bytes.size() != expected)
    return refuse(fmt::format("the checkpoint is truncated or corrupt: it has {} bytes, its header declares {}",
                              bytes.size(), expected));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
  if (fnv1a(std::span(bytes).first(bytes.size() - sizeof(stored))) != stored)
    return refuse(corrupt + " (its checksum does not match its content)");
  checkpoint.payload.assign(bytes.begin() + std::ptrdiff_t(headerSize),
                            bytes.begin() + std::ptrdiff_t(headerSize + payloadSize));
  return checkpoint;
}

Status compareIdentities(const CheckpointIdentity& checkpoint, const CheckpointIdentity& now, std::string_view what,
                         std::string_view fix) {
  const auto find = [](const CheckpointIdentity& id, const std::string& key) -> const std::string* {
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
  std::string message = fmt::format("the checkpoint is of another {}, so it cannot be continued here; ", what);
  for (std::size_t i = 0; i < differences.size(); ++i) message += (i ? "; " : "") + differences[i];
  return Error{fmt::format("{}. {}", message, fix)};
}

}  // namespace penumbra
