// Wavefront OBJ reader. Hand-written rather than tinyobjloader because that library turns an
// unparsable number into 0 without a word; here every token is checked and a bad one is reported
// with its line. Only geometry is read: positions, texture coordinates, normals, polygons and
// groups; materials, smoothing groups, lines, points and free-form geometry are skipped. A keyword
// the OBJ specification does not know is skipped too, but counted and reported in
// PolygonSoup::warnings: it may be a misspelt `v` or `f`, and a silently lost vertex shifts every
// index after it.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/text_scanner.h"

namespace rectatlas::io {
namespace {

using detail::TextScanner;

// The three index spaces a face corner refers to.
enum class IndexKind { kVertex, kTexcoord, kNormal };

const char* index_name(IndexKind kind) {
  switch (kind) {
    case IndexKind::kVertex:
      return "face index";
    case IndexKind::kTexcoord:
      return "texture coordinate index";
    case IndexKind::kNormal:
      return "normal index";
  }
  return "index";
}

const char* element_plural(IndexKind kind) {
  switch (kind) {
    case IndexKind::kVertex:
      return "vertices";
    case IndexKind::kTexcoord:
      return "texture coordinates";
    case IndexKind::kNormal:
      return "normals";
  }
  return "elements";
}

// Keywords of the OBJ specification (and the common `curv2`/`scrv` free-form ones) that describe
// nothing this reader keeps: skipped without a word.
bool is_unused_keyword(std::string_view keyword) {
  static constexpr std::string_view kUnused[] = {
      "o",         "s",     "usemtl",   "mtllib",   "l",      "p",      "vp",
      "cstype",    "deg",   "curv",     "curv2",    "surf",   "parm",   "trim",
      "hole",      "scrv",  "sp",       "end",      "bmat",   "step",   "call",
      "csh",       "lod",   "ctech",    "stech",    "maplib", "usemap", "shadow_obj",
      "trace_obj", "bevel", "c_interp", "d_interp", "con",    "mg"};
  for (const std::string_view k : kUnused)
    if (keyword == k) return true;
  return false;
}

// A positive index beyond what was defined so far: legal if the element comes later in the
// file, so it is checked once the whole file is read.
struct ForwardReference {
  std::size_t line;
  std::int64_t index;
  IndexKind kind;
};

class ObjParser {
 public:
  ObjParser(std::string_view bytes, const std::string& source)
      : bytes_(bytes), scan_(bytes, source, {.comment = '#', .continuation = true}) {}

  PolygonSoup parse() {
    reserve();
    while (!scan_.at_end()) {
      const std::string_view keyword = scan_.token();
      if (keyword == "v") {
        parse_vertex();
      } else if (keyword == "f") {
        parse_face();
      } else if (keyword == "vt") {
        parse_texcoord();
      } else if (keyword == "vn") {
        parse_normal();
      } else if (keyword == "g") {
        parse_group();
      } else if (!keyword.empty() && !is_unused_keyword(keyword)) {
        note_unknown(keyword);
      }
      // What is left of a line, and lines of other keywords, do not describe the surface.
      scan_.next_line();
    }
    return finish();
  }

 private:
  // One cheap pass counting "v " and "f " lines, so the arrays grow once.
  void reserve() {
    std::size_t v = 0, f = 0;
    const char* p = bytes_.data();
    const char* end = p + bytes_.size();
    while (p < end) {
      if (end - p > 1 && p[1] == ' ') {
        v += p[0] == 'v';
        f += p[0] == 'f';
      }
      const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
      if (nl == nullptr) break;
      p = static_cast<const char*>(nl) + 1;
    }
    soup_.positions.reserve(v);
    soup_.face_start.reserve(f + 1);
    soup_.face_vertices.reserve(3 * f);
    soup_.face_groups.reserve(f);
  }

  void parse_vertex() {
    Eigen::Vector3d p;
    p.x() = scan_.finite_number("the x coordinate", "vertex coordinate");
    p.y() = scan_.finite_number("the y coordinate", "vertex coordinate");
    p.z() = scan_.finite_number("the z coordinate", "vertex coordinate");
    // An optional w, or an r g b colour (a common extension); neither is used.
    check_rest_numeric("the w coordinate or a colour");
    soup_.positions.push_back(p);
  }

  void parse_texcoord() {
    Eigen::Vector2d t;
    t.x() = scan_.finite_number("the u coordinate", "texture coordinate");
    t.y() = 0.0;
    if (!scan_.at_line_end()) t.y() = scan_.finite_number("the v coordinate", "texture coordinate");
    check_rest_numeric("the w texture coordinate");
    soup_.texcoords.push_back(t);
  }

  void parse_normal() {
    Eigen::Vector3d n;
    n.x() = scan_.finite_number("the x component of the normal", "normal");
    n.y() = scan_.finite_number("the y component of the normal", "normal");
    n.z() = scan_.finite_number("the z component of the normal", "normal");
    if (!scan_.at_line_end())
      scan_.fail("expected the end of the line after the normal, found " +
                 scan_.describe(scan_.token()));
    soup_.normals.push_back(n);
  }

  void check_rest_numeric(std::string_view what) {
    while (!scan_.at_line_end()) scan_.number(what);
  }

  void parse_group() {
    std::string_view name = scan_.rest_of_line();
    if (name.empty()) name = "default";  // what the OBJ specification says `g` alone means
    const auto [it, inserted] = group_index_.try_emplace(
        std::string(name), static_cast<std::uint32_t>(group_index_.size()));
    if (inserted) soup_.group_names.emplace_back(name);
    current_group_ = it->second;
  }

  void parse_face() {
    corner_v_.clear();
    corner_t_.clear();
    corner_n_.clear();
    bool face_has_t = false, face_has_n = false;
    for (std::string_view tok = scan_.token(); !tok.empty(); tok = scan_.token()) {
      // Split "v", "v/t", "v//n" or "v/t/n" into fields; an empty field is an absent index.
      std::string_view fields[3];
      int count = 0;
      std::size_t start = 0;
      while (true) {
        const std::size_t slash = tok.find('/', start);
        if (count == 3) bad_corner(tok);
        fields[count++] =
            tok.substr(start, slash == std::string_view::npos ? slash : slash - start);
        if (slash == std::string_view::npos) break;
        start = slash + 1;
      }
      if (fields[0].empty()) bad_corner(tok);
      corner_v_.push_back(resolve(fields[0], tok, soup_.positions.size(), IndexKind::kVertex));
      std::uint32_t t = kNoIndex, n = kNoIndex;
      if (count > 1 && !fields[1].empty()) {
        t = resolve(fields[1], tok, soup_.texcoords.size(), IndexKind::kTexcoord);
        face_has_t = true;
      }
      if (count > 2 && !fields[2].empty()) {
        n = resolve(fields[2], tok, soup_.normals.size(), IndexKind::kNormal);
        face_has_n = true;
      }
      corner_t_.push_back(t);
      corner_n_.push_back(n);
    }
    if (corner_v_.size() < 3)
      scan_.fail("face has " + std::to_string(corner_v_.size()) +
                 (corner_v_.size() == 1 ? " corner" : " corners") + ", expected at least 3");
    // Per-corner texcoord/normal arrays exist only once some face uses them; earlier corners
    // then get kNoIndex.
    const std::size_t corners_before = soup_.face_vertices.size();
    if (face_has_t && !any_texcoords_) {
      soup_.face_texcoords.assign(corners_before, kNoIndex);
      any_texcoords_ = true;
    }
    if (face_has_n && !any_normals_) {
      soup_.face_normals.assign(corners_before, kNoIndex);
      any_normals_ = true;
    }
    if (any_texcoords_)
      soup_.face_texcoords.insert(soup_.face_texcoords.end(), corner_t_.begin(), corner_t_.end());
    if (any_normals_)
      soup_.face_normals.insert(soup_.face_normals.end(), corner_n_.begin(), corner_n_.end());
    if (soup_.face_vertices.size() + corner_v_.size() > std::numeric_limits<std::uint32_t>::max())
      scan_.fail("the file has more than 4294967295 face corners");
    soup_.add_face(corner_v_.data(), corner_v_.size());
    soup_.face_groups.push_back(current_group_);
  }

  void note_unknown(std::string_view keyword) {
    if (unknown_lines_ == 0) {
      first_unknown_line_ = scan_.line();
      first_unknown_ = detail::quote(keyword);
    }
    ++unknown_lines_;
  }

  // One line for all unknown keywords, so a file full of them gives one warning, not thousands.
  void report_unknown() {
    if (unknown_lines_ == 0) return;
    if (unknown_lines_ == 1) {
      soup_.warnings.push_back("1 line with an unknown keyword skipped: line " +
                               std::to_string(first_unknown_line_) + " (" + first_unknown_ + ")");
    } else {
      soup_.warnings.push_back(std::to_string(unknown_lines_) +
                               " lines with unknown keywords skipped, the first line " +
                               std::to_string(first_unknown_line_) + " (" + first_unknown_ + ")");
    }
  }

  [[noreturn]] void bad_corner(std::string_view tok) const {
    scan_.fail_expected("a face corner such as 7, 7/2, 7//3 or 7/2/3", tok);
  }

  // OBJ indices are 1-based, or negative to count back from the last element defined so far.
  std::uint32_t resolve(std::string_view field, std::string_view tok, std::size_t defined,
                        IndexKind kind) {
    std::int64_t index = 0;
    if (!detail::parse_int64(field, index)) bad_corner(tok);
    if (index == 0)
      scan_.fail(std::string(index_name(kind)) + " 0 is invalid: OBJ indices start at 1");
    if (index < 0) {
      if (index < -static_cast<std::int64_t>(defined))
        scan_.fail(std::string(index_name(kind)) + " " + std::to_string(index) +
                   " is out of range: " + std::to_string(defined) + " " + element_plural(kind) +
                   " precede this line");
      return static_cast<std::uint32_t>(static_cast<std::int64_t>(defined) + index);
    }
    if (index > static_cast<std::int64_t>(defined)) {
      if (index > std::numeric_limits<std::uint32_t>::max() - 1)
        out_of_range(scan_.line(), index, kind, defined);
      forward_.push_back({scan_.line(), index, kind});
    }
    return static_cast<std::uint32_t>(index - 1);
  }

  [[noreturn]] void out_of_range(std::size_t line, std::int64_t index, IndexKind kind,
                                 std::size_t count) const {
    throw InputError(scan_.source(), line, "",
                     std::string(index_name(kind)) + " " + std::to_string(index) +
                         " is out of range: the file has " + std::to_string(count) + " " +
                         element_plural(kind));
  }

  PolygonSoup finish() {
    for (const ForwardReference& ref : forward_) {
      const std::size_t count = ref.kind == IndexKind::kVertex     ? soup_.positions.size()
                                : ref.kind == IndexKind::kTexcoord ? soup_.texcoords.size()
                                                                   : soup_.normals.size();
      if (ref.index > static_cast<std::int64_t>(count))
        out_of_range(ref.line, ref.index, ref.kind, count);
    }
    report_unknown();
    if (soup_.num_faces() == 0) {
      // A file of unknown keywords only ("V", "F") is more likely not OBJ at all: say so.
      throw InputError(scan_.source(), 0, "",
                       soup_.warnings.empty()
                           ? "the file has no faces"
                           : "the file has no faces (" + soup_.warnings[0] + ")");
    }
    if (soup_.group_names.empty()) {
      soup_.face_groups.clear();
    } else {
      assign_default_group();
    }
    return std::move(soup_);
  }

  // Faces before the first `g` belong to a group named "default" (as in the OBJ specification),
  // placed first so group order follows the file.
  void assign_default_group() {
    bool any_ungrouped = false;
    for (const std::uint32_t g : soup_.face_groups) any_ungrouped |= g == kNoIndex;
    if (!any_ungrouped) return;
    std::uint32_t def = kNoIndex;
    if (const auto it = group_index_.find("default"); it != group_index_.end()) {
      def = it->second;
    } else {
      soup_.group_names.insert(soup_.group_names.begin(), "default");
      for (std::uint32_t& g : soup_.face_groups)
        if (g != kNoIndex) ++g;
      def = 0;
    }
    for (std::uint32_t& g : soup_.face_groups)
      if (g == kNoIndex) g = def;
  }

  std::string_view bytes_;
  TextScanner scan_;
  PolygonSoup soup_;
  std::vector<std::uint32_t> corner_v_, corner_t_, corner_n_;  // reused: no per-line allocation
  std::vector<ForwardReference> forward_;
  std::unordered_map<std::string, std::uint32_t> group_index_;
  std::uint32_t current_group_ = kNoIndex;
  std::size_t unknown_lines_ = 0;
  std::size_t first_unknown_line_ = 0;
  std::string first_unknown_;  // quoted
  bool any_texcoords_ = false;
  bool any_normals_ = false;
};

}  // namespace

PolygonSoup parse_obj(std::string_view bytes, const std::string& source) {
  return ObjParser(bytes, source).parse();
}

}  // namespace rectatlas::io
