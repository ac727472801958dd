// Border fairing before Phase II (src/chart/fair_borders.h).

#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "chart/fair_borders.h"
#include "two_charts.h"

namespace rectatlas {
namespace {

// A flat rectangle of near-equilateral triangles in rows along x, with straight sides (the odd
// rows end in half triangles): a border running along y zigzags.
Mesh triangle_lattice(int nx, int ny) {
  std::vector<Eigen::Vector3d> p;
  std::vector<std::vector<Index>> rows(static_cast<std::size_t>(ny) + 1);
  const double h = std::sqrt(3.0) / 2.0;
  for (int j = 0; j <= ny; ++j) {
    std::vector<double> xs;
    if (j % 2 == 0) {
      for (int i = 0; i <= nx; ++i) xs.push_back(i);
    } else {
      xs.push_back(0.0);
      for (int i = 0; i < nx; ++i) xs.push_back(i + 0.5);
      xs.push_back(nx);
    }
    for (double x : xs) {
      rows[j].push_back(static_cast<Index>(p.size()));
      p.emplace_back(x, j * h, 0.0);
    }
  }
  // Zip each pair of rows, left to right, always advancing the row whose next point is nearer.
  std::vector<std::array<Index, 3>> t;
  for (int j = 0; j < ny; ++j) {
    const std::vector<Index>& a = rows[j];
    const std::vector<Index>& b = rows[j + 1];
    std::size_t i = 0, k = 0;
    while (i + 1 < a.size() || k + 1 < b.size()) {
      const bool lower =
          k + 1 >= b.size() || (i + 1 < a.size() && p[a[i + 1]].x() <= p[b[k + 1]].x());
      if (lower) {
        t.push_back({a[i], a[i + 1], b[k]});
        ++i;
      } else {
        t.push_back({a[i], b[k + 1], b[k]});
        ++k;
      }
    }
  }
  return Mesh::from_triangles(p, t);
}

// Whether point q lies in triangle abc (within a relative tolerance).
bool in_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.norm();
  const double tol = 1e-9 * area2;
  if (std::abs(n.normalized().dot(q - a)) > 1e-9 * std::sqrt(area2)) return false;
  return (b - a).cross(q - a).dot(n) / area2 >= -tol &&
         (c - b).cross(q - b).dot(n) / area2 >= -tol && (a - c).cross(q - c).dot(n) / area2 >= -tol;
}

TEST(FairBorders, KeepsTheSurfaceAndEveryChartADisk) {
  const Mesh input = shapes::make_shape(shapes::Shape::kCreature, 20000);
  const cluster::Clustering before = cluster::cluster(input, {});
  Mesh mesh = input;
  cluster::Clustering c = before;
  const chart::detail::FairBordersResult r = chart::detail::fair_borders(mesh, c);
  ASSERT_GT(r.vertices_cut, 20U);
  EXPECT_EQ(mesh.check_invariants(), "");
  EXPECT_EQ(cluster::check_clustering(mesh, c), "");
  ASSERT_EQ(r.source.size(), mesh.num_faces());
  EXPECT_GT(mesh.num_faces(), input.num_faces());
  EXPECT_EQ(c.clusters.size(), before.clusters.size());
  EXPECT_NEAR(mesh::total_area(mesh), mesh::total_area(input), 1e-9 * mesh::total_area(input));
  // Every face lies inside the input face it came from, so the surface is the same.
  std::vector<double> area(input.num_faces(), 0.0);
  for (Face f : mesh.faces()) {
    const Face s = r.source[f.idx()];
    ASSERT_TRUE(s.is_valid() && s.idx() < input.num_faces());
    const auto sv = input.vertices(s);
    for (Vertex v : mesh.vertices(f))
      ASSERT_TRUE(in_triangle(mesh.position(v), input.position(sv[0]), input.position(sv[1]),
                              input.position(sv[2])))
          << "face " << f.idx() << " outside input face " << s.idx();
    area[s.idx()] += mesh::face_area(mesh, f);
  }
  for (Face s : input.faces())
    ASSERT_NEAR(area[s.idx()], mesh::face_area(input, s), 1e-9 * mesh::face_area(input, s));
  // Cluster face lists and areas follow the moved pieces.
  std::size_t listed = 0;
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    double a = 0.0;
    for (Face f : c.clusters[k].faces) {
      EXPECT_EQ(c.face_cluster[f.idx()], k);
      a += mesh::face_area(mesh, f);
    }
    EXPECT_NEAR(c.clusters[k].area, a, 1e-9 * mesh::total_area(mesh));
    listed += c.clusters[k].faces.size();
  }
  EXPECT_EQ(listed, mesh.num_faces());
}

TEST(FairBorders, StraightensAZigzagBorderAndLowersTheStretch) {
  // Two charts of a flat rectangle meet along a border that runs across the rows of its
  // triangles, where the border vertices alternate between wedges of 120° and 240°: a
  // rectangle side opens them all to 180°. Fairing cuts the 120° wedges off.
  const Mesh lattice = triangle_lattice(40, 24);
  // Two charts split at x = 20.25, each flattened as the plane itself.
  const cluster::Clustering cl = test::two_charts(
      lattice,
      [](const Eigen::Vector3d& centroid) -> Index { return centroid.x() < 20.25 ? 0 : 1; },
      [](const Eigen::Vector3d& p, Index) -> Eigen::Vector2d { return p.head<2>(); });
  ASSERT_EQ(cluster::check_clustering(lattice, cl), "");
  chart::ChartOptions off;
  off.fair_borders = false;
  const chart::ChartSet plain = chart::parameterize(lattice, cl, off);
  const chart::ChartSet faired = chart::parameterize(lattice, cl, {});
  EXPECT_EQ(chart::check_chart_set(plain), "");
  EXPECT_EQ(chart::check_chart_set(faired), "");
  EXPECT_EQ(plain.stats.vertices_faired, 0U);
  EXPECT_GE(faired.stats.vertices_faired, 10U);
  const double se_plain = plain.stats.stretch_optimized.efficiency;
  const double se_faired = faired.stats.stretch_optimized.efficiency;
  EXPECT_GT(se_faired, se_plain) << se_plain << " -> " << se_faired;
  EXPECT_GT(se_faired, 0.99) << se_plain << " -> " << se_faired;
  // The input faces are covered exactly by the output faces that name them.
  std::vector<double> area(lattice.num_faces(), 0.0);
  for (Face f : faired.mesh.faces())
    area[faired.source_face[f.idx()].idx()] += mesh::face_area(faired.mesh, f);
  for (Face s : lattice.faces()) ASSERT_NEAR(area[s.idx()], mesh::face_area(lattice, s), 1e-9);
}

TEST(FairBorders, LeavesStraightBordersAlone) {
  // The cube's borders are its edges: straight (every border vertex's wedges are 180° each,
  // and the edges are 90° creases).
  Mesh cube = shapes::cube(8);
  cluster::ClusterOptions one_per_side;
  one_per_side.max_chart_radius = 0.0;
  cluster::Clustering c = cluster::cluster(cube, one_per_side);
  ASSERT_EQ(c.clusters.size(), 6U);
  const std::size_t faces = cube.num_faces();
  const chart::detail::FairBordersResult r = chart::detail::fair_borders(cube, c);
  EXPECT_EQ(r.vertices_cut, 0U);
  EXPECT_EQ(cube.num_faces(), faces);
  ASSERT_EQ(r.source.size(), faces);
  for (Face f : cube.faces()) EXPECT_EQ(r.source[f.idx()], f);
}

}  // namespace
}  // namespace rectatlas
