#pragma once
// Triangle building blocks shared by the procedural shapes.

#include <rectatlas/mesh/handle.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace rectatlas::shapes::detail {

using Triangles = std::vector<std::array<Index, 3>>;

inline Index idx(std::size_t i) { return static_cast<Index>(i); }

//! Splits the quad a-b-c-d (counter-clockwise) along its shorter diagonal: the shorter diagonal
//! cuts the larger angles, which keeps the minimum triangle angle as large as it can be.
inline void add_quad(const std::vector<Eigen::Vector3d>& p, Triangles& t, Index a, Index b, Index c,
                     Index d) {
  if ((p[a] - p[c]).squaredNorm() <= (p[b] - p[d]).squaredNorm()) {
    t.push_back({a, b, c});
    t.push_back({a, c, d});
  } else {
    t.push_back({a, b, d});
    t.push_back({b, c, d});
  }
}

//! Triangles of a closed n_around × n_tube torus grid whose vertex (i, j) is p[i n_tube + j],
//! oriented outwards when d/di × d/dj points out of the surface.
inline Triangles torus_grid(const std::vector<Eigen::Vector3d>& p, std::size_t n_around,
                            std::size_t n_tube) {
  const auto at = [n_around, n_tube](std::size_t i, std::size_t j) {
    return idx((i % n_around) * n_tube + j % n_tube);
  };
  Triangles t;
  t.reserve(2 * n_around * n_tube);
  for (std::size_t i = 0; i < n_around; ++i)
    for (std::size_t j = 0; j < n_tube; ++j)
      add_quad(p, t, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return t;
}

}  // namespace rectatlas::shapes::detail
