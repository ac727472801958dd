// Format dispatch: by extension, else by content.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "io/text_scanner.h"

namespace rectatlas::io {
namespace {

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool ends_with_nocase(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  s.remove_prefix(s.size() - suffix.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    if (lower(s[i]) != suffix[i]) return false;
  return true;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// The first keyword of the first line that is neither blank nor a '#' comment.
std::string_view first_keyword(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size()) {
    while (i < bytes.size() && is_space(bytes[i])) ++i;
    if (i < bytes.size() && bytes[i] == '#') {
      while (i < bytes.size() && bytes[i] != '\n' && bytes[i] != '\r') ++i;
      continue;
    }
    break;
  }
  std::size_t end = i;
  while (end < bytes.size() && !is_space(bytes[end])) ++end;
  return bytes.substr(i, end - i);
}

bool is_binary_stl_size(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  std::uint32_t n;
  std::memcpy(&n, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  return 84 + 50 * static_cast<std::uint64_t>(n) == bytes.size();
}

}  // namespace

// Magic bytes first (PLY and OFF say what they are), then the binary STL size rule, then the
// first keyword for the text formats without magic. The text rules look past a UTF-8
// byte-order mark; the size rule counts every byte.
Format sniff_format(std::string_view bytes) {
  const std::string_view text = detail::skip_bom(bytes);
  if (text.starts_with("ply\n") || text.starts_with("ply\r")) return Format::kPly;
  const std::string_view keyword = first_keyword(text);
  if (keyword.size() >= 3 && keyword.size() <= 8 && keyword.ends_with("OFF")) return Format::kOff;
  if (is_binary_stl_size(bytes)) return Format::kStl;
  if (keyword == "solid") return Format::kStl;
  static constexpr std::string_view kObjKeywords[] = {"v", "vt", "vn",     "vp",     "f", "g",
                                                      "o", "s",  "usemtl", "mtllib", "l", "p"};
  for (const std::string_view k : kObjKeywords)
    if (keyword == k) return Format::kObj;
  return Format::kAuto;
}

Format format_from_extension(std::string_view path) {
  if (ends_with_nocase(path, ".obj")) return Format::kObj;
  if (ends_with_nocase(path, ".ply")) return Format::kPly;
  if (ends_with_nocase(path, ".off")) return Format::kOff;
  if (ends_with_nocase(path, ".stl")) return Format::kStl;
  return Format::kAuto;
}

PolygonSoup read_soup(const std::string& path, const ReadOptions& options) {
  const std::string bytes = read_file_bytes(path);
  Format format = options.format;
  if (format == Format::kAuto) format = format_from_extension(path);
  if (format == Format::kAuto) format = sniff_format(bytes);
  switch (format) {
    case Format::kObj:
      return parse_obj(bytes, path);
    case Format::kPly:
      return parse_ply(bytes, path);
    case Format::kOff:
      return parse_off(bytes, path);
    case Format::kStl:
      return parse_stl(bytes, path);
    case Format::kAuto:
      break;
  }
  throw InputError(path, 0, "",
                   "unknown mesh format: the extension is not .obj, .ply, .off or .stl and the "
                   "content is not OBJ, PLY, OFF or STL");
}

}  // namespace rectatlas::io
