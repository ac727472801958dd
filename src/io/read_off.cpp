// Object File Format (Geomview OFF) reader: "[ST][C][N][4]OFF" headers, '#' comments, the counts
// on the header line or the next one, one vertex per line, one face per line with an optional
// colour after the indices. Normals, colours and texture coordinates are read past, not kept.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "io/text_scanner.h"

namespace rectatlas::io {
namespace {

using detail::TextScanner;

// Every record takes at least one character and a line break. Header counts beyond that are
// rejected before anything is allocated; smaller ones that the file still cannot satisfy end
// with "the file ends after ..." or a message about the short record, which says more about a
// file cut short than a tighter bound would.
constexpr std::uint64_t kMinVertexBytes = 2;
constexpr std::uint64_t kMinFaceBytes = 2;
constexpr std::size_t kSmallestVertexLine = 6;  // "0 0 0\n", to bound the reservation
constexpr std::int64_t kMaxVertices = std::numeric_limits<std::uint32_t>::max() - 1;

class OffParser {
 public:
  OffParser(std::string_view bytes, const std::string& source)
      : scan_(bytes, source, {.comment = '#'}) {}

  PolygonSoup parse() {
    parse_header();
    read_vertices();
    read_faces();
    return std::move(soup_);
  }

 private:
  void parse_header() {
    if (!scan_.skip_empty_lines()) scan_.fail("the file is empty: expected an 'OFF' header");
    const std::string_view keyword = scan_.token();
    std::string_view prefix = keyword;
    if (prefix.size() < 3 || prefix.substr(prefix.size() - 3) != "OFF") bad_header(keyword);
    prefix.remove_suffix(3);
    // The optional prefixes, in the order the OFF specification gives them.
    if (prefix.starts_with("ST")) prefix.remove_prefix(2);
    if (prefix.starts_with("C")) prefix.remove_prefix(1);
    if (prefix.starts_with("N")) prefix.remove_prefix(1);
    if (prefix.starts_with("4")) {
      homogeneous_ = true;
      prefix.remove_prefix(1);
    }
    if (prefix == "n") scan_.fail("n-dimensional OFF ('nOFF') is not supported");
    if (!prefix.empty()) bad_header(keyword);

    if (scan_.at_line_end()) {
      scan_.next_line();
      if (!scan_.skip_empty_lines()) scan_.fail_expected("the vertex and face counts", {});
    }
    const std::string_view first = scan_.token();
    if (first == "BINARY") scan_.fail("binary OFF is not supported");
    num_vertices_ = count(first, "the vertex count");
    num_faces_ = count(scan_.token(), "the face count");
    if (!scan_.at_line_end()) count(scan_.token(), "the edge count");
    if (!scan_.at_line_end())
      scan_.fail("expected the end of the counts line, found " + scan_.describe(scan_.token()));
    scan_.next_line();

    const std::uint64_t left = scan_.remaining() + 1;  // the last line may lack its '\n'
    check_room(num_vertices_, "vertices", left, kMinVertexBytes);
    const std::uint64_t after_vertices =
        left - static_cast<std::uint64_t>(num_vertices_) * kMinVertexBytes;
    // Faces come after the vertices: what the vertices need at least is not theirs.
    check_room(num_faces_, "faces", after_vertices, kMinFaceBytes);
    if (num_vertices_ > kMaxVertices) scan_.fail("more than 4294967294 vertices are not supported");
    if (num_faces_ == 0) throw InputError(scan_.source(), 0, "", "the file has no faces");
  }

  [[noreturn]] void bad_header(std::string_view keyword) const {
    scan_.fail("expected an OFF header such as OFF, COFF, NOFF, CNOFF, STOFF or 4OFF, found " +
               scan_.describe(keyword));
  }

  // `left` counts one byte more than the file holds for them (the last line's missing '\n').
  void check_room(std::int64_t n, const char* what, std::uint64_t left, std::uint64_t per) const {
    const std::uint64_t room = left / per;
    if (static_cast<std::uint64_t>(n) <= room) return;
    scan_.fail("the header declares " + std::to_string(n) + " " + what +
               ", but the file has room for at most " + std::to_string(room) + " (" +
               std::to_string(left > 0 ? left - 1 : 0) + " bytes left for them, at least " +
               std::to_string(per) + " bytes each)");
  }

  std::int64_t count(std::string_view tok, const char* what) const {
    std::int64_t n = 0;
    if (!detail::parse_int64(tok, n) || n < 0)
      scan_.fail_expected(std::string("a non-negative integer for ") + what, tok);
    return n;
  }

  void read_vertices() {
    soup_.positions.reserve(
        std::min(static_cast<std::size_t>(num_vertices_), scan_.remaining() / kSmallestVertexLine));
    for (std::int64_t i = 0; i < num_vertices_; ++i) {
      if (!scan_.skip_empty_lines()) ends_after(i, num_vertices_, "vertices");
      Eigen::Vector3d p;
      p.x() = scan_.number("the x coordinate");
      p.y() = scan_.number("the y coordinate");
      p.z() = scan_.number("the z coordinate");
      if (homogeneous_) p /= scan_.number("the w coordinate");
      for (int axis = 0; axis < 3; ++axis) scan_.check_finite(p[axis], "vertex coordinate");
      while (!scan_.at_line_end()) scan_.number("a vertex normal, colour or texture coordinate");
      soup_.positions.push_back(p);
      scan_.next_line();
    }
  }

  void read_faces() {
    soup_.face_start.reserve(static_cast<std::size_t>(num_faces_) + 1);  // <= bytes / 2
    for (std::int64_t f = 0; f < num_faces_; ++f) {
      if (!scan_.skip_empty_lines()) ends_after(f, num_faces_, "faces");
      const std::string_view tok = scan_.token();
      std::int64_t n = 0;
      if (!detail::parse_int64(tok, n) || n < 0)
        scan_.fail_expected("the face's vertex count", tok);
      if (n < 3)
        scan_.fail("face has " + std::to_string(n) + " vertex " + (n == 1 ? "index" : "indices") +
                   ", expected at least 3");
      // Each index takes at least two bytes: a count the rest of the file cannot hold is not
      // looped over (and the line check below would stop it anyway).
      if (static_cast<std::uint64_t>(n) > scan_.remaining() / 2 + 1)
        scan_.fail("face vertex count " + std::to_string(n) +
                   " is larger than the rest of the file can hold");
      if (soup_.face_vertices.size() + static_cast<std::uint64_t>(n) >
          std::numeric_limits<std::uint32_t>::max())
        scan_.fail("the file has more than 4294967295 face corners");
      for (std::int64_t c = 0; c < n; ++c) {
        const std::string_view index_tok = scan_.token();
        std::int64_t v = 0;
        if (!detail::parse_int64(index_tok, v))
          scan_.fail_expected("vertex index " + std::to_string(c + 1) + " of " + std::to_string(n),
                              index_tok);
        if (v < 0 || v >= num_vertices_)
          scan_.fail("vertex index " + std::to_string(v) + " is out of range: the file has " +
                     std::to_string(num_vertices_) + " vertices");
        soup_.face_vertices.push_back(static_cast<std::uint32_t>(v));
      }
      soup_.face_start.push_back(static_cast<std::uint32_t>(soup_.face_vertices.size()));
      while (!scan_.at_line_end()) scan_.number("a face colour value");
      scan_.next_line();
    }
  }

  [[noreturn]] void ends_after(std::int64_t done, std::int64_t total, const char* what) const {
    scan_.fail("the file ends after " + std::to_string(done) + " of " + std::to_string(total) +
               " " + what);
  }

  TextScanner scan_;
  PolygonSoup soup_;
  std::int64_t num_vertices_ = 0;
  std::int64_t num_faces_ = 0;
  bool homogeneous_ = false;
};

}  // namespace

PolygonSoup parse_off(std::string_view bytes, const std::string& source) {
  return OffParser(bytes, source).parse();
}

}  // namespace rectatlas::io
