#pragma once
// Between numpy arrays and the library's types: the checks on arrays passed in, read-only views
// of arrays held by a result object, and JSON reports as Python objects.

#include <rectatlas/mesh/handle.h>
#include <rectatlas/mesh/soup.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace rectatlas::python {

namespace py = pybind11;

//! A triangle soup from an (n, 3) float array of positions and an (m, 3) integer array of
//! corners, copied (the half-edge mesh keeps its own arrays). Lists and other array-likes are
//! converted first. \throws UsageError for a wrong shape, a dtype that is not a real float
//! (positions) or an integer (faces), or an array that is not C-contiguous; InputError for no
//! vertex or face, a coordinate that is not finite, or a corner index out of range.
PolygonSoup soup_from_arrays(const py::handle& vertices, const py::handle& faces);

//! A read-only numpy array of `shape` over `data` (C order), which `owner` keeps alive: no copy.
template <class T>
py::array view(const T* data, const std::vector<py::ssize_t>& shape, const py::handle& owner) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (std::size_t k = shape.size(); k-- > 0;) {
    strides[k] = stride;
    stride *= shape[k];
  }
  py::array out(py::dtype::of<T>(), shape, strides, data, owner);
  out.attr("flags").attr("writeable") = false;
  return out;
}

//! Views of common layouts: n 3-vectors as (n, 3), n triples of 2-vectors as (n, 3, 2).
py::array view_rows(const std::vector<Eigen::Vector3d>& rows, const py::handle& owner);
py::array view_corners(const std::vector<std::array<Eigen::Vector2d, 3>>& corners,
                       const py::handle& owner);
py::array view_triangles(const std::vector<std::array<Index, 3>>& triangles,
                         const py::handle& owner);

//! A property getter: the read-only 1-D view of the vector get(data) returns, `self` its owner.
template <class Data, class Get>
auto vector_property(Get get) {
  return [get](const py::object& self) {
    const auto& v = get(self.cast<Data&>());
    return view(v.data(), {static_cast<py::ssize_t>(v.size())}, self);
  };
}

//! An atlas image (pixel (x, y) at y·W + x, y = 0 the bottom row) as a new array of Out (float32
//! by default) of (H, W) scalars or (H, W, 3) 3-vectors, row 0 the top as in the image files.
template <class Out = float, class T>
py::array top_first(const std::vector<T>& image, std::int64_t w, std::int64_t h) {
  constexpr bool scalar = std::is_arithmetic_v<T>;
  constexpr py::ssize_t channels = scalar ? 1 : 3;
  std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(h), static_cast<py::ssize_t>(w)};
  if (!scalar) shape.push_back(channels);
  py::array_t<Out> out(shape);
  Out* dst = out.mutable_data();
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const T& value = image[static_cast<std::size_t>(y * w + x)];
      Out* to = dst + channels * ((h - 1 - y) * w + x);
      if constexpr (scalar)
        *to = static_cast<Out>(value);
      else
        for (int c = 0; c < 3; ++c) to[c] = static_cast<Out>(value[c]);
    }
  return out;
}

//! A new numpy array that owns a copy of `values` (for results computed on each call).
template <class T>
py::array copy_array(const std::vector<T>& values, const std::vector<py::ssize_t>& shape) {
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

//! The JSON value as dicts, lists, str, int, float, bool and None.
py::object to_python(const nlohmann::json& value);

}  // namespace rectatlas::python
