#include "convert.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace rectatlas::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k > 0 ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// The argument as an (n, 3) C-contiguous array of `kind` ('f': real float, 'i': integer).
py::array checked_array(const py::handle& value, const char* name, char kind) {
  py::array a;
  if (py::isinstance<py::array>(value)) {
    a = py::reinterpret_borrow<py::array>(value);
  } else {
    try {
      a = py::module_::import("numpy").attr("asarray")(value);
    } catch (const py::error_already_set& e) {
      throw UsageError(fmt::format("{}: not an array: {}", name, e.what()));
    }
  }
  const char got = a.dtype().kind();
  const bool float_ok = kind == 'f' && got == 'f' && (a.itemsize() == 4 || a.itemsize() == 8);
  const bool int_ok = kind == 'i' && (got == 'i' || got == 'u');
  if (!float_ok && !int_ok)
    throw UsageError(fmt::format("{}: expected {} array, got dtype {}", name,
                                 kind == 'f' ? "a float32 or float64" : "an integer",
                                 py::str(a.dtype()).cast<std::string>()));
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw UsageError(fmt::format("{}: expected an ({}, 3) array, got shape {}", name,
                                 kind == 'f' ? "n" : "m", shape_text(a)));
  if ((a.flags() & py::array::c_style) == 0)
    throw UsageError(
        fmt::format("{}: the array is not C-contiguous (a transposed or sliced view); pass "
                    "numpy.ascontiguousarray({})",
                    name, name));
  return a;
}

template <class T>
void read_indices(const py::array& a, std::size_t vertices, PolygonSoup& soup) {
  const T* data = static_cast<const T*>(a.data());
  const std::size_t m = static_cast<std::size_t>(a.shape(0));
  soup.face_vertices.resize(3 * m);
  soup.face_start.resize(m + 1);
  for (std::size_t f = 0; f < m; ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      // Widened first, sign-extended on purpose: a negative int8 index stays negative.
      // NOLINTNEXTLINE(bugprone-signed-char-misuse)
      const auto index = static_cast<std::int64_t>(data[3 * f + k]);
      const bool negative = index < 0;
      if (negative || static_cast<std::uint64_t>(index) >= vertices)
        throw InputError("", 0, fmt::format("face {}", f),
                         fmt::format("corner {}: vertex index {} is out of range ({} vertices)", k,
                                     static_cast<long long>(index), vertices));
      soup.face_vertices[3 * f + k] = static_cast<std::uint32_t>(index);
    }
    soup.face_start[f + 1] = static_cast<std::uint32_t>(3 * (f + 1));
  }
}

template <class T>
void read_positions(const py::array& a, PolygonSoup& soup) {
  const T* data = static_cast<const T*>(a.data());
  const std::size_t n = static_cast<std::size_t>(a.shape(0));
  soup.positions.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector3d p(data[3 * v], data[3 * v + 1], data[3 * v + 2]);
    if (!p.allFinite())
      throw InputError("", 0, fmt::format("vertex {}", v),
                       fmt::format("coordinate ({}, {}, {}) is not finite", p.x(), p.y(), p.z()));
    soup.positions[v] = p;
  }
}

}  // namespace

PolygonSoup soup_from_arrays(const py::handle& vertices, const py::handle& faces) {
  const py::array v = checked_array(vertices, "vertices", 'f');
  const py::array f = checked_array(faces, "faces", 'i');
  if (v.shape(0) == 0) throw InputError("", 0, "", "no vertices");
  if (f.shape(0) == 0) throw InputError("", 0, "", "no faces");
  if (static_cast<std::uint64_t>(v.shape(0)) >= std::numeric_limits<std::uint32_t>::max() ||
      static_cast<std::uint64_t>(f.shape(0)) >= std::numeric_limits<std::uint32_t>::max() / 3)
    throw InputError("", 0, "", "more than 2^32 vertices or corners");
  PolygonSoup soup;
  if (v.itemsize() == 4)
    read_positions<float>(v, soup);
  else
    read_positions<double>(v, soup);
  const auto n = static_cast<std::size_t>(v.shape(0));
  const bool is_signed = f.dtype().kind() == 'i';
  switch (f.itemsize()) {
    case 1:
      is_signed ? read_indices<std::int8_t>(f, n, soup) : read_indices<std::uint8_t>(f, n, soup);
      break;
    case 2:
      is_signed ? read_indices<std::int16_t>(f, n, soup) : read_indices<std::uint16_t>(f, n, soup);
      break;
    case 4:
      is_signed ? read_indices<std::int32_t>(f, n, soup) : read_indices<std::uint32_t>(f, n, soup);
      break;
    default:
      is_signed ? read_indices<std::int64_t>(f, n, soup) : read_indices<std::uint64_t>(f, n, soup);
      break;
  }
  return soup;
}

py::array view_rows(const std::vector<Eigen::Vector3d>& rows, const py::handle& owner) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  return view(rows.empty() ? nullptr : rows.front().data(),
              {static_cast<py::ssize_t>(rows.size()), 3}, owner);
}

py::array view_corners(const std::vector<std::array<Eigen::Vector2d, 3>>& corners,
                       const py::handle& owner) {
  static_assert(sizeof(std::array<Eigen::Vector2d, 3>) == 6 * sizeof(double));
  return view(corners.empty() ? nullptr : corners.front()[0].data(),
              {static_cast<py::ssize_t>(corners.size()), 3, 2}, owner);
}

py::array view_triangles(const std::vector<std::array<Index, 3>>& triangles,
                         const py::handle& owner) {
  static_assert(sizeof(std::array<Index, 3>) == 3 * sizeof(Index));
  return view(triangles.empty() ? nullptr : triangles.front().data(),
              {static_cast<py::ssize_t>(triangles.size()), 3}, owner);
}

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const nlohmann::json& item : value) out.append(to_python(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : value.items()) out[py::str(key)] = to_python(item);
      return out;
    }
    default:
      return py::none();
  }
}

}  // namespace rectatlas::python
