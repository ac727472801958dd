// Stanford PLY reader: ASCII, binary little endian and binary big endian. Reads the `vertex`
// element's x, y, z and the `face` element's vertex_indices (or vertex_index) list; every other
// property and element is skipped by its declared layout. There is no packaged PLY library on
// Debian (README.md: dependencies are Debian packages), and a hand-written one can check every
// count against the bytes left.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "io/text_scanner.h"

namespace rectatlas::io {
namespace {

using detail::TextScanner;

enum class Type : std::uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat, kDouble };
enum class Encoding { kAscii, kLittleEndian, kBigEndian };

std::size_t type_size(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat:
      return 4;
    case Type::kDouble:
      return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::kFloat && t != Type::kDouble; }

bool parse_type(std::string_view name, Type& t) {
  struct Entry {
    std::string_view name;
    Type type;
  };
  static constexpr Entry kTypes[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},     {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},   {"short", Type::kInt16},   {"int16", Type::kInt16},
      {"ushort", Type::kUint16}, {"uint16", Type::kUint16}, {"int", Type::kInt32},
      {"int32", Type::kInt32},   {"uint", Type::kUint32},   {"uint32", Type::kUint32},
      {"float", Type::kFloat},   {"float32", Type::kFloat}, {"double", Type::kDouble},
      {"float64", Type::kDouble}};
  for (const Entry& e : kTypes) {
    if (e.name == name) {
      t = e.type;
      return true;
    }
  }
  return false;
}

struct Property {
  std::string_view name;
  bool is_list = false;
  Type count_type = Type::kUint8;  // lists only
  Type type = Type::kFloat;        // the value, or a list's item type
};

struct Element {
  std::string_view name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;  // of its `element` header line
};

template <class U>
U byte_swap(U u) {
  if constexpr (sizeof(U) == 2) return static_cast<U>(__builtin_bswap16(u));
  if constexpr (sizeof(U) == 4) return static_cast<U>(__builtin_bswap32(u));
  if constexpr (sizeof(U) == 8) return static_cast<U>(__builtin_bswap64(u));
  return u;
}

template <class T>
T load(const char* p, bool swap) {
  using U = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U u;
  std::memcpy(&u, p, sizeof(U));
  if (swap) u = byte_swap(u);
  return std::bit_cast<T>(u);
}

// Reads a scalar of the file's type as R. Integer reads of float types cannot happen: the header
// check only lets integer types count or index lists.
template <class R>
R load_as(const char* p, Type t, bool swap) {
  if constexpr (std::is_floating_point_v<R>) {
    if (t == Type::kFloat) return static_cast<R>(load<float>(p, swap));
    if (t == Type::kDouble) return static_cast<R>(load<double>(p, swap));
  }
  switch (t) {
    case Type::kInt8:
      return static_cast<R>(load<std::int8_t>(p, swap));
    case Type::kUint8:
      return static_cast<R>(load<std::uint8_t>(p, swap));
    case Type::kInt16:
      return static_cast<R>(load<std::int16_t>(p, swap));
    case Type::kUint16:
      return static_cast<R>(load<std::uint16_t>(p, swap));
    case Type::kInt32:
      return static_cast<R>(load<std::int32_t>(p, swap));
    case Type::kUint32:
      return static_cast<R>(load<std::uint32_t>(p, swap));
    case Type::kFloat:
    case Type::kDouble:
      break;  // read above when R is a floating-point type
  }
  return R{};
}

constexpr std::int64_t kMaxVertices = std::numeric_limits<std::uint32_t>::max() - 1;

class PlyParser {
 public:
  PlyParser(std::string_view bytes, const std::string& source)
      : bytes_(bytes), source_(source), scan_(bytes, source, {.comment = '\0'}) {}

  PolygonSoup parse() {
    parse_header();
    find_properties();
    // Sizes before "no faces": a count the file cannot hold is the first thing wrong with it,
    // whether or not it also lacks faces.
    check_sizes();
    if (face_ == kNone || elements_[face_].count == 0)
      throw InputError(source_, 0, "", "the file has no faces");
    if (encoding_ == Encoding::kAscii) {
      read_ascii();
    } else {
      read_binary();
    }
    return std::move(soup_);
  }

 private:
  // -- header ----------------------------------------------------------------------------------
  void parse_header() {
    const std::string_view magic = scan_.token();
    if (magic != "ply" || !scan_.at_line_end())
      scan_.fail("expected 'ply' on the first line, found " + scan_.describe(magic));
    // A header whose first line ends in "\r\n" ends its last line the same way; a lone '\r'
    // before binary data must not swallow a data byte 0x0a.
    const std::size_t after_magic = scan_.offset();
    const bool crlf = after_magic + 1 < bytes_.size() && bytes_[after_magic] == '\r' &&
                      bytes_[after_magic + 1] == '\n';
    scan_.next_line();
    bool have_format = false;
    while (true) {
      if (scan_.at_end()) scan_.fail("the header has no 'end_header' line");
      const std::string_view keyword = scan_.token();
      if (keyword == "format") {
        const std::string_view name = scan_.token();
        if (name == "ascii") {
          encoding_ = Encoding::kAscii;
        } else if (name == "binary_little_endian") {
          encoding_ = Encoding::kLittleEndian;
        } else if (name == "binary_big_endian") {
          encoding_ = Encoding::kBigEndian;
        } else {
          scan_.fail("unknown PLY format " + scan_.describe(name) +
                     ": expected ascii, binary_little_endian or binary_big_endian");
        }
        have_format = true;
      } else if (keyword == "element") {
        Element e;
        e.name = scan_.token();
        if (e.name.empty()) scan_.fail_expected("an element name", e.name);
        const std::string_view count = scan_.token();
        std::int64_t n = 0;
        if (!detail::parse_int64(count, n) || n < 0)
          scan_.fail_expected("a non-negative element count", count);
        e.count = static_cast<std::uint64_t>(n);
        e.line = scan_.line();
        elements_.push_back(std::move(e));
      } else if (keyword == "property") {
        if (elements_.empty()) scan_.fail("a property comes before any element");
        elements_.back().properties.push_back(parse_property());
      } else if (keyword == "end_header") {
        if (!scan_.at_line_end()) scan_.fail("unexpected text after 'end_header'");
        std::size_t data = scan_.offset();
        if (data < bytes_.size()) {
          if (bytes_[data] == '\r' && crlf) ++data;
          ++data;  // '\n' or a lone '\r'
        }
        data_ = std::min(data, bytes_.size());
        break;
      } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
        scan_.fail("unknown header keyword " + detail::quote(keyword) +
                   ": expected format, element, property, comment, obj_info or end_header");
      }
      if (!have_format && keyword != "comment" && keyword != "obj_info" && !keyword.empty())
        scan_.fail("expected a 'format' line after 'ply', found " + detail::quote(keyword));
      scan_.next_line();
    }
    if (!have_format) scan_.fail("the header has no 'format' line");
    if (encoding_ == Encoding::kAscii) scan_.next_line();
  }

  Property parse_property() {
    Property p;
    std::string_view type = scan_.token();
    if (type == "list") {
      p.is_list = true;
      const std::string_view count_type = scan_.token();
      if (!parse_type(count_type, p.count_type)) unknown_type(count_type);
      if (!is_integer(p.count_type))
        scan_.fail("list count type " + detail::quote(count_type) + " is not an integer type");
      type = scan_.token();
    }
    if (!parse_type(type, p.type)) unknown_type(type);
    p.name = scan_.token();
    if (p.name.empty()) scan_.fail_expected("a property name", p.name);
    return p;
  }

  [[noreturn]] void unknown_type(std::string_view type) const {
    scan_.fail("unknown property type " + scan_.describe(type) +
               ": expected char, uchar, short, ushort, int, uint, float, double or a sized name "
               "such as int32");
  }

  void find_properties() {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const Element& el = elements_[e];
      if (el.name == "vertex" && vertex_ == kNone) {
        vertex_ = e;
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const Property& p = el.properties[i];
          for (int axis = 0; axis < 3; ++axis)
            if (!p.is_list && p.name == kAxes[axis] && xyz_[axis] == kNone) xyz_[axis] = i;
        }
        for (int axis = 0; axis < 3; ++axis)
          if (xyz_[axis] == kNone)
            throw InputError(
                source_, el.line, "",
                "the vertex element has no scalar '" + std::string(kAxes[axis]) + "' property");
      } else if (el.name == "face" && face_ == kNone) {
        face_ = e;
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const Property& p = el.properties[i];
          if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") &&
              indices_ == kNone)
            indices_ = i;
        }
        if (indices_ == kNone)
          throw InputError(source_, el.line, "",
                           "the face element has no 'vertex_indices' or 'vertex_index' list");
        if (!is_integer(el.properties[indices_].type))
          throw InputError(source_, el.line, "", "the face vertex indices are not an integer type");
      }
    }
    num_vertices_ = vertex_ == kNone ? 0 : elements_[vertex_].count;
  }

  // Every element needs some minimum number of bytes per entry; a header count that the rest of
  // the file cannot hold is rejected here, before anything is allocated or looped over.
  void check_sizes() const {
    std::uint64_t left = bytes_.size() - data_;
    for (const Element& el : elements_) {
      std::uint64_t per = 0;
      for (const Property& p : el.properties) {
        if (encoding_ == Encoding::kAscii) {
          per += 2;  // one digit and one separator, at least
        } else {
          per += type_size(p.is_list ? p.count_type : p.type);
        }
      }
      if (per == 0) continue;
      // ASCII: the last value of the file may lack its separator.
      const std::uint64_t room = (left + (encoding_ == Encoding::kAscii ? 1 : 0)) / per;
      if (el.count > room)
        throw InputError(source_, el.line, "",
                         "the header declares " + std::to_string(el.count) + " " +
                             detail::plural(el.name) + ", but the file has room for at most " +
                             std::to_string(room) + " (" + std::to_string(left) +
                             " bytes left for them, at least " + std::to_string(per) +
                             (per == 1 ? " byte each)" : " bytes each)"));
      left -= std::min(left, el.count * per);
    }
    if (num_vertices_ > static_cast<std::uint64_t>(kMaxVertices))
      throw InputError(source_, 0, "", "more than 4294967294 vertices are not supported");
  }

  void reserve(std::size_t e) {
    const std::size_t n = static_cast<std::size_t>(elements_[e].count);  // see check_sizes()
    if (e == vertex_) soup_.positions.reserve(n);
    if (e == face_) {
      soup_.face_start.reserve(n + 1);
      soup_.face_vertices.reserve(std::min<std::size_t>(3 * n, bytes_.size()));
    }
  }

  // -- binary ----------------------------------------------------------------------------------
  void read_binary() {
    const bool swap =
        (encoding_ == Encoding::kLittleEndian) != (std::endian::native == std::endian::little);
    const char* p = bytes_.data() + data_;
    const char* const end = bytes_.data() + bytes_.size();
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const Element& el = elements_[e];
      if (el.properties.empty()) continue;  // takes no bytes, however many entries
      reserve(e);
      for (std::uint64_t i = 0; i < el.count; ++i) {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        for (std::size_t k = 0; k < el.properties.size(); ++k) {
          const Property& prop = el.properties[k];
          if (!prop.is_list) {
            const std::size_t size = type_size(prop.type);
            if (static_cast<std::size_t>(end - p) < size) truncated(el, i);
            if (e == vertex_) {
              for (int axis = 0; axis < 3; ++axis)
                if (k == xyz_[axis]) position[axis] = load_as<double>(p, prop.type, swap);
            }
            p += size;
            continue;
          }
          const std::size_t count_size = type_size(prop.count_type);
          if (static_cast<std::size_t>(end - p) < count_size) truncated(el, i);
          const std::int64_t count = load_as<std::int64_t>(p, prop.count_type, swap);
          p += count_size;
          if (count < 0) binary_fail(el, i, "list has a negative count " + std::to_string(count));
          const std::size_t item = type_size(prop.type);
          if (static_cast<std::uint64_t>(count) > static_cast<std::uint64_t>(end - p) / item)
            truncated(el, i);
          if (e == face_ && k == indices_) add_binary_face(el, i, p, count, prop.type, swap);
          p += static_cast<std::size_t>(count) * item;
        }
        if (e == vertex_) {
          if (!position.allFinite())
            binary_fail(
                el, i,
                position.array().isNaN().any() ? "coordinate is NaN" : "coordinate is infinite");
          soup_.positions.push_back(position);
        }
      }
    }
  }

  void add_binary_face(const Element& el, std::uint64_t i, const char* p, std::int64_t count,
                       Type type, bool swap) {
    check_face_size(el, i, count);
    const std::size_t item = type_size(type);
    const std::size_t first = soup_.face_vertices.size();
    for (std::int64_t c = 0; c < count; ++c, p += item) {
      const std::int64_t v = load_as<std::int64_t>(p, type, swap);
      if (v < 0 || static_cast<std::uint64_t>(v) >= num_vertices_) {
        soup_.face_vertices.resize(first);
        binary_fail(el, i, index_message(v));
      }
      soup_.face_vertices.push_back(static_cast<std::uint32_t>(v));
    }
    soup_.face_start.push_back(static_cast<std::uint32_t>(soup_.face_vertices.size()));
  }

  void check_face_size(const Element& el, std::uint64_t i, std::int64_t count) {
    if (count < 3) {
      const std::string message = "has " + std::to_string(count) + " vertex " +
                                  (count == 1 ? "index" : "indices") + ", expected at least 3";
      if (encoding_ == Encoding::kAscii) scan_.fail("face " + message);
      binary_fail(el, i, message);
    }
    if (soup_.face_vertices.size() + static_cast<std::uint64_t>(count) >
        std::numeric_limits<std::uint32_t>::max())
      throw InputError(source_, 0, "", "the file has more than 4294967295 face corners");
  }

  std::string index_message(std::int64_t v) const {
    return "vertex index " + std::to_string(v) + " is out of range: the file has " +
           std::to_string(num_vertices_) + " vertices";
  }

  [[noreturn]] void truncated(const Element& el, std::uint64_t i) const {
    const std::string message = "the file ends after " + std::to_string(i) + " of " +
                                std::to_string(el.count) + " " + detail::plural(el.name);
    if (encoding_ == Encoding::kAscii) scan_.fail(message);
    throw InputError(source_, 0, "", message);
  }

  [[noreturn]] void binary_fail(const Element& el, std::uint64_t i,
                                const std::string& message) const {
    throw InputError(source_, 0, std::string(el.name) + " " + std::to_string(i), message);
  }

  // -- ASCII -----------------------------------------------------------------------------------
  void read_ascii() {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const Element& el = elements_[e];
      if (el.properties.empty()) continue;
      reserve(e);
      for (std::uint64_t i = 0; i < el.count; ++i) {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();
        for (std::size_t k = 0; k < el.properties.size(); ++k) {
          const Property& prop = el.properties[k];
          if (!prop.is_list) {
            const bool is_xyz = e == vertex_ && (k == xyz_[0] || k == xyz_[1] || k == xyz_[2]);
            const double value = ascii_number(el, i, prop.name, is_xyz);
            if (e == vertex_) {
              for (int axis = 0; axis < 3; ++axis)
                if (k == xyz_[axis]) position[axis] = value;
            }
            continue;
          }
          const std::int64_t count = ascii_int(el, i, "a list count");
          if (count < 0) scan_.fail("list has a negative count " + std::to_string(count));
          // Each item takes at least two bytes; a count the rest cannot hold is not looped over.
          if (static_cast<std::uint64_t>(count) > scan_.remaining() / 2 + 1)
            scan_.fail("list count " + std::to_string(count) + " is larger than the rest of " +
                       "the file can hold");
          const bool is_face = e == face_ && k == indices_;
          if (is_face) check_face_size(el, i, count);
          for (std::int64_t c = 0; c < count; ++c) {
            if (!is_face) {
              ascii_number(el, i, prop.name, false);
              continue;
            }
            const std::int64_t v = ascii_int(el, i, "a vertex index");
            if (v < 0 || static_cast<std::uint64_t>(v) >= num_vertices_)
              scan_.fail(index_message(v));
            soup_.face_vertices.push_back(static_cast<std::uint32_t>(v));
          }
          if (is_face)
            soup_.face_start.push_back(static_cast<std::uint32_t>(soup_.face_vertices.size()));
        }
        if (e == vertex_) soup_.positions.push_back(position);
      }
    }
  }

  double ascii_number(const Element& el, std::uint64_t i, std::string_view property,
                      bool is_coordinate) {
    const std::string_view tok = scan_.stream_token();
    if (tok.empty()) truncated(el, i);
    double value = 0.0;
    if (!detail::parse_double(tok, value))
      scan_.fail_expected(
          "a number for the " + std::string(el.name) + " property '" + std::string(property) + "'",
          tok);
    if (is_coordinate) scan_.check_finite(value, "vertex coordinate");
    return value;
  }

  std::int64_t ascii_int(const Element& el, std::uint64_t i, const std::string& what) {
    const std::string_view tok = scan_.stream_token();
    if (tok.empty()) truncated(el, i);
    std::int64_t value = 0;
    if (!detail::parse_int64(tok, value)) scan_.fail_expected(what, tok);
    return value;
  }

  static constexpr std::string_view kAxes[3] = {"x", "y", "z"};
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  std::string_view bytes_;
  const std::string& source_;
  TextScanner scan_;
  Encoding encoding_ = Encoding::kAscii;
  std::vector<Element> elements_;
  std::size_t data_ = 0;  // offset of the first byte after the header
  std::size_t vertex_ = kNone, face_ = kNone, indices_ = kNone;
  std::size_t xyz_[3] = {kNone, kNone, kNone};
  std::uint64_t num_vertices_ = 0;
  PolygonSoup soup_;
};

}  // namespace

PolygonSoup parse_ply(std::string_view bytes, const std::string& source) {
  return PlyParser(bytes, source).parse();
}

}  // namespace rectatlas::io
