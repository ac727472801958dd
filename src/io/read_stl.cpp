// STL reader, ASCII and binary. STL stores three positions per triangle and no indices, so equal
// positions are merged here (first occurrence order, deterministic); anything else (welding
// near-equal positions) is repair's job.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/text_scanner.h"

namespace rectatlas::io {
namespace {

using detail::TextScanner;

constexpr std::size_t kHeaderBytes = 84;    // 80-byte header + uint32 triangle count
constexpr std::size_t kTriangleBytes = 50;  // normal, 3 corners (12 floats), uint16 attribute

// Maps bit-identical positions to one index. Open addressing over a power-of-two table of
// index+1 (0 = empty), grown at half load; -0.0 is stored as +0.0 so the two zeros merge.
class PositionIndex {
 public:
  PositionIndex(std::vector<Eigen::Vector3d>& positions, std::size_t expected)
      : positions_(positions) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, 0);
  }

  std::uint32_t insert(Eigen::Vector3d p) {
    p += Eigen::Vector3d::Zero();  // -0.0 + 0.0 == +0.0
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = hash(p) & mask;; s = (s + 1) & mask) {
      const std::uint32_t slot = slots_[s];
      if (slot == 0) {
        positions_.push_back(p);
        slots_[s] = static_cast<std::uint32_t>(positions_.size());
        if (2 * positions_.size() > slots_.size()) grow();
        return static_cast<std::uint32_t>(positions_.size() - 1);
      }
      if (positions_[slot - 1] == p) return slot - 1;
    }
  }

 private:
  static std::size_t hash(const Eigen::Vector3d& p) {
    std::uint64_t h = std::bit_cast<std::uint64_t>(p.x()) * 0x9e3779b97f4a7c15ULL;
    h ^= std::bit_cast<std::uint64_t>(p.y()) * 0xc2b2ae3d27d4eb4fULL;
    h ^= std::bit_cast<std::uint64_t>(p.z()) * 0x165667b19e3779f9ULL;
    h ^= h >> 29U;
    h *= 0xbf58476d1ce4e5b9ULL;
    return static_cast<std::size_t>(h ^ (h >> 32U));
  }

  void grow() {
    slots_.assign(slots_.size() * 2, 0);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = 0; i < positions_.size(); ++i) {
      std::size_t s = hash(positions_[i]) & mask;
      while (slots_[s] != 0) s = (s + 1) & mask;
      slots_[s] = static_cast<std::uint32_t>(i + 1);
    }
  }

  std::vector<Eigen::Vector3d>& positions_;
  std::vector<std::uint32_t> slots_;
};

float load_float_le(const char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return std::bit_cast<float>(u);
}

std::uint32_t load_u32_le(const char* p) {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return u;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i]) return false;
  }
  return true;
}

// ASCII STL never contains a NUL byte; binary STL practically always does (attribute counts,
// zero normals), also when its 80-byte header begins with "solid".
bool looks_ascii(std::string_view bytes) {
  bytes = detail::skip_bom(bytes);
  std::size_t i = 0;
  while (i < bytes.size() && (detail::is_blank(bytes[i]) || detail::is_line_end(bytes[i]))) ++i;
  return iequals(bytes.substr(i, 5), "solid") && bytes.find('\0') == std::string_view::npos;
}

PolygonSoup parse_binary(std::string_view bytes, const std::string& source) {
  const std::uint64_t n = load_u32_le(bytes.data() + 80);
  PolygonSoup soup;
  if (n == 0) throw InputError(source, 0, "", "the file has no faces");
  soup.face_start.reserve(n + 1);
  soup.face_vertices.reserve(3 * n);
  PositionIndex index(soup.positions, n);
  const char* p = bytes.data() + kHeaderBytes;
  for (std::uint64_t t = 0; t < n; ++t, p += kTriangleBytes) {
    std::uint32_t corners[3];
    for (std::size_t c = 0; c < 3; ++c) {
      const char* q = p + 12 + 12 * c;
      const Eigen::Vector3d v(load_float_le(q), load_float_le(q + 4), load_float_le(q + 8));
      if (!v.allFinite())
        throw InputError(
            source, 0, "triangle " + std::to_string(t),
            v.array().isNaN().any() ? "vertex coordinate is NaN" : "vertex coordinate is infinite");
      corners[c] = index.insert(v);
    }
    soup.add_face(corners, 3);
  }
  return soup;
}

PolygonSoup parse_ascii(std::string_view bytes, const std::string& source) {
  TextScanner scan(bytes, source, {.comment = '\0'});
  PolygonSoup soup;
  // A facet takes well over 100 bytes; this estimate only sizes the hash table.
  PositionIndex index(soup.positions, bytes.size() / 256);
  std::vector<std::uint32_t> corners;
  const auto expect = [&scan](std::string_view keyword) {
    const std::string_view tok = scan.stream_token();
    if (!iequals(tok, keyword)) scan.fail_expected(detail::quote(keyword), tok);
  };
  for (std::string_view tok = scan.stream_token(); !tok.empty(); tok = scan.stream_token()) {
    if (!iequals(tok, "solid")) scan.fail_expected("'solid'", tok);
    scan.next_line();  // the solid's name
    while (true) {
      tok = scan.stream_token();
      if (iequals(tok, "endsolid")) {
        scan.next_line();
        break;
      }
      if (!iequals(tok, "facet")) scan.fail_expected("'facet' or 'endsolid'", tok);
      expect("normal");
      for (const char* axis : {"the normal's x", "the normal's y", "the normal's z"})
        scan.number(axis);  // repair recomputes orientation; the normal is not kept
      expect("outer");
      expect("loop");
      corners.clear();
      while (true) {
        tok = scan.stream_token();
        if (iequals(tok, "endloop")) break;
        if (!iequals(tok, "vertex")) scan.fail_expected("'vertex' or 'endloop'", tok);
        Eigen::Vector3d v;
        v.x() = scan.finite_number("the x coordinate", "vertex coordinate");
        v.y() = scan.finite_number("the y coordinate", "vertex coordinate");
        v.z() = scan.finite_number("the z coordinate", "vertex coordinate");
        corners.push_back(index.insert(v));
      }
      if (corners.size() < 3)
        scan.fail("facet has " + std::to_string(corners.size()) +
                  (corners.size() == 1 ? " vertex" : " vertices") + ", expected at least 3");
      expect("endfacet");
      soup.add_face(corners.data(), corners.size());
    }
  }
  if (soup.num_faces() == 0) throw InputError(source, 0, "", "the file has no faces");
  return soup;
}

}  // namespace

PolygonSoup parse_stl(std::string_view bytes, const std::string& source) {
  // The "solid" prefix is not trusted: many binary exporters start their header with it. The
  // size rule decides first; an ASCII file can only match it by chance above 27 GB.
  if (bytes.size() >= kHeaderBytes) {
    const std::uint64_t n = load_u32_le(bytes.data() + 80);
    if (kHeaderBytes + kTriangleBytes * n == bytes.size()) return parse_binary(bytes, source);
  }
  if (looks_ascii(bytes)) return parse_ascii(bytes, source);
  if (bytes.size() < kHeaderBytes)
    throw InputError(source, 0, "",
                     "the file is " + std::to_string(bytes.size()) +
                         " bytes long, too short for a binary STL (at least 84 bytes) and not "
                         "ASCII STL");
  const std::uint64_t n = load_u32_le(bytes.data() + 80);
  const std::uint64_t expected = kHeaderBytes + kTriangleBytes * n;
  // Far too short for its count: garbage, not a file cut off in the middle.
  if (expected / 2 > bytes.size())
    throw InputError(source, 0, "",
                     "not an STL file: neither ASCII STL nor binary STL, whose header would "
                     "declare " +
                         std::to_string(n) + " triangles (" + std::to_string(expected) +
                         " bytes) in a file of " + std::to_string(bytes.size()) + " bytes");
  if (bytes.size() < expected)
    throw InputError(source, 0, "",
                     "the file ends after " +
                         std::to_string((bytes.size() - kHeaderBytes) / kTriangleBytes) + " of " +
                         std::to_string(n) + " triangles");
  throw InputError(source, 0, "",
                   "the binary STL header declares " + std::to_string(n) + " triangles (" +
                       std::to_string(expected) + " bytes) but the file is " +
                       std::to_string(bytes.size()) + " bytes long");
}

}  // namespace rectatlas::io
