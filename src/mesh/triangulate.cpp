#include "mesh/triangulate.h"

#include <rectatlas/mesh/geometry2d.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rectatlas::detail {
namespace {

bool inside_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c) {
  return mesh::orient2(a, b, p) >= 0.0 && mesh::orient2(b, c, p) >= 0.0 &&
         mesh::orient2(c, a, p) >= 0.0;
}

// Ear clipping never cuts an ear at a straight corner, but what remains may end as three
// collinear corners (a polygon with points along a straight row, as the n-gons of a quad mesh):
// such a triangle's long edge is flipped with the triangle across it, where both new triangles
// turn the polygon's way.
void flip_flat_triangles(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& normal,
                         std::vector<std::array<Index, 3>>& out, std::size_t first) {
  const auto turns = [&](Index a, Index b, Index c) {
    return (points[b] - points[a]).cross(points[c] - points[a]).dot(normal);
  };
  for (std::size_t pass = 0; pass < out.size() - first; ++pass) {
    bool flipped = false;
    for (std::size_t t = first; t < out.size(); ++t) {
      auto tri = out[t];
      double longest = 0.0;
      int at = 0;  // the corner opposite the longest edge goes in the middle
      for (int k = 0; k < 3; ++k) {
        const double l = (points[tri[(k + 2) % 3]] - points[tri[k]]).squaredNorm();
        if (l > longest) {
          longest = l;
          at = (k + 1) % 3;
        }
      }
      std::rotate(tri.begin(), tri.begin() + (at + 2) % 3, tri.end());
      const auto [a, b, c] = tri;
      if ((points[b] - points[a]).cross(points[c] - points[a]).norm() > 1e-12 * longest) continue;
      for (std::size_t u = first; u < out.size(); ++u) {
        const auto& o = out[u];
        int k = 0;
        while (k < 3 && !(o[k] == a && o[(k + 1) % 3] == c)) ++k;
        if (u == t || k == 3) continue;
        const Index x = o[(k + 2) % 3];
        if (turns(a, b, x) <= 0.0 || turns(b, c, x) <= 0.0) break;
        out[t] = {a, b, x};
        out[u] = {b, c, x};
        flipped = true;
        break;
      }
    }
    if (!flipped) return;
  }
}

}  // namespace

bool triangulate_polygon(std::span<const Eigen::Vector3d> points,
                         std::vector<std::array<Index, 3>>& out) {
  const auto n = static_cast<Index>(points.size());
  if (n < 3) return true;
  if (n == 3) {
    out.push_back({0, 1, 2});
    return true;
  }
  // Newell's normal is robust for non-planar and non-convex polygons.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (Index i = 0; i < n; ++i) normal += points[i].cross(points[(i + 1) % n]);
  const auto fan = [&] {
    for (Index i = 1; i + 1 < n; ++i) out.push_back({0, i, i + 1});
  };
  if (!(normal.squaredNorm() > 0.0)) {
    fan();
    return false;
  }
  normal.normalize();
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d v = normal.cross(u);
  std::vector<Eigen::Vector2d> p(n);
  for (Index i = 0; i < n; ++i) p[i] = {points[i].dot(u), points[i].dot(v)};

  std::vector<Index> ring(n);
  std::iota(ring.begin(), ring.end(), Index{0});
  const std::size_t first_out = out.size();
  std::size_t guard = 0;
  std::size_t i = 0;
  while (ring.size() > 3 && guard < 2 * ring.size()) {
    const std::size_t m = ring.size();
    const Index a = ring[(i + m - 1) % m], b = ring[i % m], c = ring[(i + 1) % m];
    bool ear = mesh::orient2(p[a], p[b], p[c]) > 0.0;
    for (std::size_t k = 0; ear && k < m; ++k) {
      const Index q = ring[k];
      if (q != a && q != b && q != c && inside_triangle(p[q], p[a], p[b], p[c])) ear = false;
    }
    if (ear) {
      out.push_back({a, b, c});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % m));
      guard = 0;
    } else {
      ++i;
      ++guard;
    }
    i %= ring.size();
  }
  if (ring.size() == 3) {
    out.push_back({ring[0], ring[1], ring[2]});
    flip_flat_triangles(points, normal, out, first_out);
    return true;
  }
  out.resize(first_out);
  fan();
  return false;
}

}  // namespace rectatlas::detail
