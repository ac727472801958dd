// Small exact shapes for tests and examples. Every shape is built as an indexed triangle list with
// shared vertices and counter-clockwise (outward) orientation, then handed to
// Mesh::from_triangles(), which checks that it is a consistent manifold.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "mesh/quad_grid.h"

namespace rectatlas::shapes {
namespace {

using detail::add_quad;
using detail::idx;
using detail::Triangles;

void require(bool ok, const char* what) {
  if (!ok) throw UsageError(what);
}

}  // namespace

Mesh tetrahedron() {
  // Base in z = 0, apex above its centroid at height sqrt(2/3): all six edges have length 1.
  const double s3 = std::sqrt(3.0);
  std::vector<Eigen::Vector3d> p = {{0.0, 0.0, 0.0},
                                    {1.0, 0.0, 0.0},
                                    {0.5, s3 / 2.0, 0.0},
                                    {0.5, s3 / 6.0, std::sqrt(2.0 / 3.0)}};
  const std::array<std::array<Index, 3>, 4> t = {{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}}};
  return Mesh::from_triangles(std::move(p), t);
}

Mesh single_triangle() {
  std::vector<Eigen::Vector3d> p = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  const std::array<std::array<Index, 3>, 1> t = {{{0, 1, 2}}};
  return Mesh::from_triangles(std::move(p), t);
}

Mesh grid(std::size_t nx, std::size_t ny, double width, double height) {
  require(nx >= 1 && ny >= 1, "shapes::grid: nx and ny must be at least 1");
  require(width > 0.0 && height > 0.0, "shapes::grid: width and height must be positive");
  std::vector<Eigen::Vector3d> p;
  p.reserve((nx + 1) * (ny + 1));
  for (std::size_t j = 0; j <= ny; ++j) {
    for (std::size_t i = 0; i <= nx; ++i) {
      p.emplace_back(width * static_cast<double>(i) / static_cast<double>(nx),
                     height * static_cast<double>(j) / static_cast<double>(ny), 0.0);
    }
  }
  Triangles t;
  t.reserve(2 * nx * ny);
  const auto at = [nx](std::size_t i, std::size_t j) { return idx(j * (nx + 1) + i); };
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      // +z normal: (i,j) → (i+1,j) → (i+1,j+1) → (i,j+1) is counter-clockwise seen from above.
      add_quad(p, t, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return Mesh::from_triangles(std::move(p), t);
}

Mesh cube(std::size_t n) {
  require(n >= 1, "shapes::cube: n must be at least 1");
  // Vertices are lattice points (i, j, k) ∈ [0, n]³ on the surface. Points on a cube edge are
  // shared by two or three sides and are looked up in a map; the (many more) points inside a
  // side belong to that side alone.
  std::vector<Eigen::Vector3d> p;
  p.reserve(6 * n * n + 2);
  std::unordered_map<std::uint64_t, Index> edge_points;
  const auto coord = [n](std::size_t i) {
    return 2.0 * static_cast<double>(i) / static_cast<double>(n) - 1.0;
  };
  const auto vertex = [&](std::array<std::size_t, 3> l) {
    int extremes = 0;
    for (std::size_t c : l) extremes += (c == 0 || c == n) ? 1 : 0;
    const auto make = [&] {
      p.emplace_back(coord(l[0]), coord(l[1]), coord(l[2]));
      return idx(p.size() - 1);
    };
    if (extremes < 2) return make();
    const std::uint64_t key = (static_cast<std::uint64_t>(l[0]) << 42U) |
                              (static_cast<std::uint64_t>(l[1]) << 21U) |
                              static_cast<std::uint64_t>(l[2]);
    const auto it = edge_points.find(key);
    if (it != edge_points.end()) return it->second;
    const Index v = make();
    edge_points.emplace(key, v);
    return v;
  };
  Triangles t;
  t.reserve(12 * n * n);
  std::vector<Index> side((n + 1) * (n + 1));
  for (std::size_t axis = 0; axis < 3; ++axis) {
    for (std::size_t high = 0; high < 2; ++high) {
      // e_u × e_v = e_axis, so (u, v) is counter-clockwise seen from +axis; the low side swaps
      // them to stay counter-clockwise seen from outside.
      std::size_t u = (axis + 1) % 3;
      std::size_t v = (axis + 2) % 3;
      if (high == 0) std::swap(u, v);
      for (std::size_t b = 0; b <= n; ++b) {
        for (std::size_t a = 0; a <= n; ++a) {
          std::array<std::size_t, 3> l{};
          l[axis] = high * n;
          l[u] = a;
          l[v] = b;
          side[b * (n + 1) + a] = vertex(l);
        }
      }
      for (std::size_t b = 0; b < n; ++b) {
        for (std::size_t a = 0; a < n; ++a) {
          const std::size_t q = b * (n + 1) + a;
          add_quad(p, t, side[q], side[q + 1], side[q + n + 2], side[q + n + 1]);
        }
      }
    }
  }
  return Mesh::from_triangles(std::move(p), t);
}

Mesh holed_plate(std::size_t holes, std::size_t n) {
  require(holes >= 1, "shapes::holed_plate: holes must be at least 1");
  require(n >= 1, "shapes::holed_plate: n must be at least 1");
  // Unit voxels (x, y, 0), 0 ≤ x ≤ 2·holes, 0 ≤ y ≤ 2, less the holes (2h + 1, 1): every hole is
  // ringed by eight full voxels, so no two voxels touch along an edge alone and the surface is
  // manifold. Its sides facing an empty voxel or the outside, n × n quads each.
  const std::size_t nx = 2 * holes + 1, ny = 3;
  const auto full = [&](long x, long y, long z) {
    if (x < 0 || y < 0 || z != 0 || x >= static_cast<long>(nx) || y >= static_cast<long>(ny))
      return false;
    return !(y == 1 && x % 2 == 1);
  };
  std::vector<Eigen::Vector3d> p;
  std::unordered_map<std::uint64_t, Index> points;
  const auto vertex = [&](std::array<std::size_t, 3> l) {
    const std::uint64_t key = (static_cast<std::uint64_t>(l[0]) << 42U) |
                              (static_cast<std::uint64_t>(l[1]) << 21U) |
                              static_cast<std::uint64_t>(l[2]);
    const auto [it, added] = points.emplace(key, idx(p.size()));
    if (added) {
      const double s = 1.0 / static_cast<double>(n);
      p.emplace_back(s * static_cast<double>(l[0]) - 0.5 * static_cast<double>(nx),
                     s * static_cast<double>(l[1]) - 0.5 * static_cast<double>(ny),
                     s * static_cast<double>(l[2]) - 0.5);
    }
    return it->second;
  };
  Triangles t;
  std::vector<Index> side((n + 1) * (n + 1));
  for (std::size_t y = 0; y < ny; ++y)
    for (std::size_t x = 0; x < nx; ++x) {
      if (!full(static_cast<long>(x), static_cast<long>(y), 0)) continue;
      const std::array<std::size_t, 3> voxel{x, y, 0};
      for (std::size_t axis = 0; axis < 3; ++axis)
        for (std::size_t high = 0; high < 2; ++high) {
          std::array<long, 3> next{static_cast<long>(x), static_cast<long>(y), 0};
          next[axis] += high == 1 ? 1 : -1;
          if (full(next[0], next[1], next[2])) continue;
          // As cube(): (u, v) counter-clockwise seen from outside.
          std::size_t u = (axis + 1) % 3;
          std::size_t v = (axis + 2) % 3;
          if (high == 0) std::swap(u, v);
          for (std::size_t b = 0; b <= n; ++b)
            for (std::size_t a = 0; a <= n; ++a) {
              std::array<std::size_t, 3> l{};
              l[axis] = (voxel[axis] + high) * n;
              l[u] = voxel[u] * n + a;
              l[v] = voxel[v] * n + b;
              side[b * (n + 1) + a] = vertex(l);
            }
          for (std::size_t b = 0; b < n; ++b)
            for (std::size_t a = 0; a < n; ++a) {
              const std::size_t q = b * (n + 1) + a;
              add_quad(p, t, side[q], side[q + 1], side[q + n + 2], side[q + n + 1]);
            }
        }
    }
  return Mesh::from_triangles(std::move(p), t);
}

Mesh cylinder(std::size_t n_around, std::size_t n_along, double radius, double length) {
  require(n_around >= 3, "shapes::cylinder: n_around must be at least 3");
  require(n_along >= 1, "shapes::cylinder: n_along must be at least 1");
  require(radius > 0.0 && length > 0.0, "shapes::cylinder: radius and length must be positive");
  // Rings of n_around vertices at z = length * k / n_along, k = 0 .. n_along.
  std::vector<Eigen::Vector3d> p;
  p.reserve(n_around * (n_along + 1));
  for (std::size_t k = 0; k <= n_along; ++k) {
    const double z = length * static_cast<double>(k) / static_cast<double>(n_along);
    for (std::size_t i = 0; i < n_around; ++i) {
      const double phi =
          2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n_around);
      p.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z);
    }
  }
  Triangles t;
  t.reserve(2 * n_around * n_along);
  const auto at = [n_around](std::size_t i, std::size_t k) {
    return idx(k * n_around + i % n_around);
  };
  for (std::size_t k = 0; k < n_along; ++k) {
    for (std::size_t i = 0; i < n_around; ++i) {
      // Increasing angle then increasing z: counter-clockwise seen from outside.
      add_quad(p, t, at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1));
    }
  }
  return Mesh::from_triangles(std::move(p), t);
}

Mesh sphere(std::size_t n_around, std::size_t n_along, double radius) {
  require(n_around >= 3, "shapes::sphere: n_around must be at least 3");
  require(n_along >= 2, "shapes::sphere: n_along must be at least 2");
  require(radius > 0.0, "shapes::sphere: radius must be positive");
  // n_along latitude bands between the poles: n_along - 1 rings of n_around vertices, plus the
  // south pole (vertex 0) and the north pole (last vertex).
  // V = n_around (n_along - 1) + 2, F = 2 n_around (n_along - 1).
  const std::size_t rings = n_along - 1;
  std::vector<Eigen::Vector3d> p;
  p.reserve(n_around * rings + 2);
  p.emplace_back(0.0, 0.0, -radius);
  for (std::size_t k = 1; k <= rings; ++k) {
    const double theta = std::numbers::pi * static_cast<double>(k) / static_cast<double>(n_along);
    const double z = -radius * std::cos(theta);
    const double rho = radius * std::sin(theta);
    for (std::size_t i = 0; i < n_around; ++i) {
      const double phi =
          2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n_around);
      p.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
    }
  }
  p.emplace_back(0.0, 0.0, radius);
  const Index south = 0;
  const Index north = idx(p.size() - 1);
  const auto at = [n_around](std::size_t i, std::size_t k) {
    return idx(1 + (k - 1) * n_around + i % n_around);
  };
  Triangles t;
  t.reserve(2 * n_around * rings);
  for (std::size_t i = 0; i < n_around; ++i) t.push_back({south, at(i + 1, 1), at(i, 1)});
  for (std::size_t k = 1; k < rings; ++k) {
    for (std::size_t i = 0; i < n_around; ++i) {
      add_quad(p, t, at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1));
    }
  }
  for (std::size_t i = 0; i < n_around; ++i) t.push_back({north, at(i, rings), at(i + 1, rings)});
  return Mesh::from_triangles(std::move(p), t);
}

Mesh torus(std::size_t n_around, std::size_t n_tube, double major_radius, double minor_radius) {
  require(n_around >= 3 && n_tube >= 3, "shapes::torus: n_around and n_tube must be at least 3");
  require(minor_radius > 0.0 && major_radius > minor_radius,
          "shapes::torus: need major_radius > minor_radius > 0");
  // Around the z axis; vertex (i, j) at angle theta_i around z and phi_j around the tube, with
  // phi = 0 on the outer equator and increasing towards +z.
  std::vector<Eigen::Vector3d> p;
  p.reserve(n_around * n_tube);
  for (std::size_t i = 0; i < n_around; ++i) {
    const double theta =
        2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n_around);
    for (std::size_t j = 0; j < n_tube; ++j) {
      const double phi =
          2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(n_tube);
      const double rho = major_radius + minor_radius * std::cos(phi);
      p.emplace_back(rho * std::cos(theta), rho * std::sin(theta), minor_radius * std::sin(phi));
    }
  }
  // d/dtheta × d/dphi points outwards on the outer equator (phi = 0): e_theta × e_z = e_rho.
  const Triangles t = detail::torus_grid(p, n_around, n_tube);
  return Mesh::from_triangles(std::move(p), t);
}

}  // namespace rectatlas::shapes
