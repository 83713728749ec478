#include "engine/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <random>
#include <string>

#include <fmt/format.h>

namespace penumbra {

namespace fs = std::filesystem;

namespace {

Error cannotWrite(const fs::path& target, const std::string& reason) {
  return Error{fmt::format("cannot write '{}': {}", target.string(), reason)};
}

std::string systemReason(int errorNumber) { return std::strerror(errorNumber); }

/// The folder a relative name like "out.exr" lands in.
fs::path folderOf(const fs::path& target) {
  const fs::path parent = target.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

/// A name no other writer, thread or process, can be using: the process id
/// and a per-process counter make it unique among live writers, and a random
/// part keeps a stale file of a crashed run with a reused pid from matching.
/// The dot hides it from listings; the target's extension stays last so that
/// tools which look at the name still see the right format.
fs::path temporaryName(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  static thread_local std::mt19937 random{std::random_device{}()};
  const std::string name = fmt::format(".{}.tmp-{}-{}-{:08x}{}", target.stem().string(), ::getpid(),
                                       counter.fetch_add(1), random(), target.extension().string());
  return folderOf(target) / name;
}

/// Reserves a temporary name by creating the file exclusively.
Result<fs::path> createTemporary(const fs::path& target) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    fs::path temp = temporaryName(target);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temp;
    }
    if (errno == EEXIST) continue;
    if (errno == EACCES || errno == EPERM || errno == EROFS) {
      return cannotWrite(target, fmt::format("folder '{}' is not writable ({})", folderOf(target).string(),
                                             systemReason(errno)));
    }
    return cannotWrite(target, fmt::format("cannot create a file in '{}' ({})", folderOf(target).string(),
                                           systemReason(errno)));
  }
  return cannotWrite(target, "could not find an unused temporary name beside it");
}

/// Forces the data to disk before the rename publishes it, so that after a
/// crash the target is either the old file or the complete new one.
Status syncFile(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error{systemReason(errno)};
  const int rc = ::fsync(fd);
  const int syncError = errno;
  ::close(fd);
  if (rc != 0) return Error{systemReason(syncError)};
  return {};
}

/// Makes the rename itself durable; best effort, since some file systems
/// refuse fsync on folders and the file is already complete either way.
void syncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

Status checkTarget(const fs::path& target) {
  if (target.empty()) return Error{"cannot write a file with an empty name"};
  if (!target.has_filename()) return cannotWrite(target, "the name ends in a folder separator; give a file name");
  std::error_code ec;
  const fs::path folder = folderOf(target);
  const fs::file_status folderStatus = fs::status(folder, ec);
  if (!fs::exists(folderStatus)) {
    return cannotWrite(target, fmt::format("folder '{}' does not exist; create it first", folder.string()));
  }
  if (!fs::is_directory(folderStatus)) return cannotWrite(target, fmt::format("'{}' is not a folder", folder.string()));
  if (fs::is_directory(fs::status(target, ec))) return cannotWrite(target, "a folder of that name is in the way");
  return {};
}

}  // namespace

Status writeFileAtomically(const fs::path& target, const std::function<Status(const fs::path& tempPath)>& writer) {
  if (Status s = checkTarget(target); !s) return s;
  Result<fs::path> temp = createTemporary(target);
  if (!temp) return temp.error();
  const fs::path tempPath = temp.value();

  const auto fail = [&](const std::string& reason) -> Status {
    std::error_code ignored;
    fs::remove(tempPath, ignored);
    return cannotWrite(target, reason);
  };

  Status written;
  try {
    written = writer(tempPath);
  } catch (const std::bad_alloc&) {
    return fail("out of memory");
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (...) {
    return fail("unknown error");
  }
  if (!written) return fail(written.message());
  if (Status s = syncFile(tempPath); !s) return fail("flushing to disk failed: " + s.message());

  std::error_code ec;
  fs::rename(tempPath, target, ec);
  if (ec) return fail("renaming the finished file into place failed: " + ec.message());
  syncFolder(folderOf(target));
  return {};
}

Status prepareAtomicTarget(const fs::path& target) {
  std::error_code ec;
  if (target.empty()) return Error{"an output file name is empty"};
  if (fs::is_directory(target, ec)) return cannotWrite(target, "it is a folder; give a file name");
  const fs::path folder = folderOf(target);
  if (!fs::exists(folder, ec)) {
    fs::create_directories(folder, ec);
    if (ec)
      return cannotWrite(target, fmt::format("its folder '{}' does not exist and cannot be made ({})", folder.string(),
                                             ec.message()));
  } else if (!fs::is_directory(folder, ec)) {
    return cannotWrite(target, fmt::format("'{}' is not a folder", folder.string()));
  }
  Result<fs::path> probe = createTemporary(target);
  if (!probe) return probe.error();
  fs::remove(probe.value(), ec);
  return {};
}

Status writeBytesAtomically(const fs::path& target, std::span<const unsigned char> bytes) {
  return writeFileAtomically(target, [bytes](const fs::path& tempPath) -> Status {
    std::FILE* file = std::fopen(tempPath.c_str(), "wb");
    if (!file) return Error{systemReason(errno)};
    errno = 0;
    const std::size_t written = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), file);
    const int writeError = errno;
    // fclose reports what the buffered writes could not do (a full disk, say).
    errno = 0;
    const bool closed = std::fclose(file) == 0;
    const int closeError = errno;
    if (written != bytes.size()) return Error{writeError != 0 ? systemReason(writeError) : "short write"};
    if (!closed) return Error{closeError != 0 ? systemReason(closeError) : "closing the file failed"};
    return {};
  });
}

Status writeTextAtomically(const fs::path& target, std::string_view text) {
  return writeBytesAtomically(target, std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

}  // namespace penumbra
