#pragma once
// The container of a checkpoint: the state of a computation stopped early,
// kept so that a later run continues it (radiosity/checkpoint.h keeps a
// solve's iterate in one).
//
// The file: a text header ("penumbra KIND checkpoint", "version N", the
// computation's identity as "identity KEY VALUE" lines, the kind's own
// "KEY VALUE" lines, "payload BYTES", then "end"), the payload (raw
// little-endian bytes), and last a 64-bit FNV-1a of everything before it, so
// that a truncated or altered file is refused rather than continued. It is
// written atomically (engine/atomic_file.h): a crash leaves the previous
// checkpoint or the new one, whole.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/status.h"

namespace penumbra {

/// (name, value) pairs, in a fixed order, that must be the same for a run to
/// continue another's checkpoint.
using CheckpointIdentity = std::vector<std::pair<std::string, std::string>>;

struct CheckpointFile {
  CheckpointIdentity identity;
  /// The kind's own header lines; keys are single words, values one line.
  std::vector<std::pair<std::string, std::string>> fields;
  std::vector<unsigned char> payload;

  /// The field's value; nullptr when the header has none of that name.
  const std::string* field(std::string_view key) const;
};

/// "FILE.penumbra-checkpoint": where a run writing FILE keeps its checkpoint.
std::filesystem::path checkpointBeside(const std::filesystem::path& output);

/// 64-bit FNV-1a.
std::uint64_t fnv1a(std::span<const unsigned char> bytes);

/// Written atomically; `kind` is one word ("radiosity").
Status writeCheckpointFile(const std::filesystem::path& file, std::string_view kind, std::uint32_t version,
                           const CheckpointFile& checkpoint);

/// The checkpoint of `kind` and `version` in `file`, its checksum checked;
/// an Error naming the file and what is wrong (missing, not a checkpoint, of
/// another kind, another format version, truncated, corrupt), ending in
/// `fix` ("solve again without --resume").
Result<CheckpointFile> readCheckpointFile(const std::filesystem::path& file, std::string_view kind,
                                          std::uint32_t version, std::string_view fix);

/// Empty when the identities agree; otherwise an Error that names each entry
/// that differs with both values: "the checkpoint is of another WHAT, so it
/// cannot be continued here; KEY: the checkpoint's is 'A', this command's
/// 'B'; ... . FIX".
Status compareIdentities(const CheckpointIdentity& checkpoint, const CheckpointIdentity& now, std::string_view what,
                         std::string_view fix);

/// Appends values' bytes as they lie in memory (the format is little-endian).
class PayloadWriter {
 public:
  template <class T>
  void put(const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void putArray(std::span<const T> values) {
    const auto* p = reinterpret_cast<const unsigned char*>(values.data());
    bytes_.insert(bytes_.end(), p, p + values.size_bytes());
  }
  std::vector<unsigned char> take() { return std::move(bytes_); }

 private:
  std::vector<unsigned char> bytes_;
};

/// Reads a payload back, every read bounded by its end.
class PayloadReader {
 public:
  explicit PayloadReader(std::span<const unsigned char> bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& value) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  /// Exactly out.size() values, or false with nothing read past the end.
  template <class T>
  bool getArray(std::span<T> out) {
    if ((bytes_.size() - at_) / sizeof(T) < out.size()) return false;
    if (!out.empty()) std::memcpy(out.data(), bytes_.data() + at_, out.size_bytes());
    at_ += out.size_bytes();
    return true;
  }
  bool atEnd() const { return at_ == bytes_.size(); }

 private:
  std::span<const unsigned char> bytes_;
  std::size_t at_ = 0;
};

}  // namespace penumbra
