#include "engine/input_file.h"

#include <fmt/format.h>

#include <string>

#include "engine/system_memory.h"

namespace penumbra {
namespace {

const char* kindOf(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::directory: return "a folder";
    case std::filesystem::file_type::character: return "a character device";
    case std::filesystem::file_type::block: return "a block device";
    case std::filesystem::file_type::fifo: return "a FIFO (named pipe)";
    case std::filesystem::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

}  // namespace

Status checkInputFile(const std::filesystem::path& file, std::string_view what, std::uintmax_t maxBytes,
                      std::string_view tooLargeFix) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(file, ec);
  if (status.type() == std::filesystem::file_type::not_found)
    return Error{fmt::format("{}: cannot open the {}: no such file", file.string(), what)};
  if (ec) return Error{fmt::format("{}: cannot open the {}: {}", file.string(), what, ec.message())};
  if (status.type() != std::filesystem::file_type::regular)
    return Error{fmt::format("{}: the {} is {}, not a regular file; give the path of a {}", file.string(), what,
                             kindOf(status.type()), what)};
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return Error{fmt::format("{}: cannot read the size of the {}: {}", file.string(), what, ec.message())};
  if (size > maxBytes)
    return Error{fmt::format("{}: the {} is {}, more than the {} it may be{}{}", file.string(), what,
                             readableBytes(size), readableBytes(maxBytes), tooLargeFix.empty() ? "" : "; ",
                             tooLargeFix)};
  return {};
}

}  // namespace penumbra
