#include "engine/ply_header.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

namespace penumbra {
namespace {

/// Bytes of one binary value of a PLY scalar type; 0 for an unknown name.
int scalarBytes(std::string_view type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t minimumBytes = 0;  // the least one instance can take in the file
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

void checkPlyHeader(const std::filesystem::path& file, const std::string& name, const SourceLocation& where) {
  std::ifstream in(file, std::ios::binary);
  std::string first;
  if (!std::getline(in, first) || first.rfind("ply", 0) != 0) return;  // not PLY inside; assimp decides
  const auto refuse = [&](int line, const std::string& what) {
    throw InputError(where, fmt::format("mesh file {}: PLY header line {}: {}", name, line, what),
                     "the file is truncated, damaged or not a PLY file");
  };
  if (first != "ply" && first != "ply\r") refuse(1, "the first line must be \"ply\"");

  constexpr int kMaxHeaderLines = 10000;
  bool binary = false, sawFormat = false, ended = false;
  std::vector<Element> elements;
  int lineNumber = 1;
  for (std::string line; !ended && std::getline(in, line);) {
    if (++lineNumber > kMaxHeaderLines) refuse(lineNumber, "no end_header in the first 10000 lines");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = words(line);
    if (w.empty()) refuse(lineNumber, "an empty line");
    const std::string& keyword = w[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header" && w.size() == 1) {
      ended = true;
    } else if (keyword == "format") {
      if (w.size() != 3 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        refuse(lineNumber, fmt::format("\"{}\" is not a format line (ascii, binary_little_endian or "
                                       "binary_big_endian, then a version)", line));
      binary = w[1] != "ascii";
      sawFormat = true;
    } else if (keyword == "element") {
      std::uint64_t count = 0;
      const std::string& c = w.size() == 3 ? w[2] : std::string();
      const auto [end, error] = std::from_chars(c.data(), c.data() + c.size(), count);
      if (w.size() != 3 || error != std::errc() || end != c.data() + c.size())
        refuse(lineNumber, fmt::format("\"{}\" is not \"element NAME COUNT\" with a whole COUNT", line));
      elements.push_back({w[1], count, 0});
    } else if (keyword == "property") {
      if (elements.empty()) refuse(lineNumber, "a property before any element");
      const bool list = w.size() == 5 && w[1] == "list";
      if (list ? (scalarBytes(w[2]) == 0 || scalarBytes(w[3]) == 0) : (w.size() != 3 || scalarBytes(w[1]) == 0))
        refuse(lineNumber, fmt::format("\"{}\" is not \"property TYPE NAME\" or \"property list TYPE TYPE NAME\" "
                                       "with PLY's types",
                                       line));
      // A list may be empty, so only its count is certain; in ASCII every
      // value takes a digit and a separator at the least.
      elements.back().minimumBytes += binary ? std::uint64_t(scalarBytes(list ? w[2] : w[1])) : 2;
    } else {
      refuse(lineNumber, fmt::format("\"{}\" is not a PLY header line (the header ends at a line \"end_header\")",
                                     line));
    }
  }
  if (!ended) refuse(lineNumber, "the header has no end_header line");
  if (!sawFormat) refuse(lineNumber, "the header has no format line");

  const std::streamoff headerEnd = in.tellg();
  std::error_code ec;
  const std::uintmax_t fileBytes = std::filesystem::file_size(file, ec);
  if (ec || headerEnd < 0) return;  // assimp reports what it cannot read
  const std::uint64_t available = fileBytes - std::uint64_t(headerEnd);
  std::uint64_t needed = 0;
  for (const Element& e : elements) {
    // Saturating: a count near 2^64 must not wrap to a small need.
    const std::uint64_t bytes = e.minimumBytes == 0 ? 0
                                : e.count > available / e.minimumBytes ? available + 1
                                                                       : e.count * e.minimumBytes;
    needed = std::min(available + 1, needed + bytes);
    if (needed > available)
      throw InputError(where,
                       fmt::format("mesh file {}: the PLY header declares {} {} elements, more than the {} bytes "
                                   "after the header can hold",
                                   name, e.count, e.name, available),
                       "the file is truncated, or its header's counts are wrong");
  }
}

}  // namespace penumbra
