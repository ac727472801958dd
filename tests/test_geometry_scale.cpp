// Lengths, areas and bounds of mesh/geometry.h at scales near the ends of the doubles, where the
// plain formulas' squares overflow or underflow, and bit for bit the plain formulas elsewhere.

#include <gtest/gtest.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace rectatlas {
namespace {

// The triangle (s, 0, 0), (0, s, 0), (0, 0, s): edges sqrt(2)·s, area sqrt(3)/2·s², box diagonal
// sqrt(3)·s.
Mesh corner_triangle(double s) {
  const std::array<Index, 3> tri[] = {{0, 1, 2}};
  return Mesh::from_triangles({{s, 0, 0}, {0, s, 0}, {0, 0, s}}, tri);
}

void expect_relative(double got, double want) {
  EXPECT_TRUE(std::isfinite(got)) << got;
  EXPECT_NEAR(got / want, 1.0, 1e-12) << got << " vs " << want;
}

// Near 1e300 the squares overflowed (inf), near 1e-300 and 1e-160 they underflowed (0, or a
// subnormal 6 parts in 1e6 off at 1e-160).
TEST(GeometryScale, LengthsAndDiagonalAtAnyScale) {
  for (const double s : {1e300, 1e-300, 1e200, 1e-200, 1e-160, 1.5e-154, 1e160, 1e308, 1e-307}) {
    SCOPED_TRACE(s);
    const Mesh mesh = corner_triangle(s);
    expect_relative(mesh::bounding_box(mesh).diagonal(), std::sqrt(3.0) * s);
    for (Edge e : mesh.edges()) expect_relative(mesh::edge_length(mesh, e), std::sqrt(2.0) * s);
    const mesh::EdgeLengthStats stats = mesh::edge_length_stats(mesh);
    for (const double l : {stats.min, stats.mean, stats.median, stats.max})
      expect_relative(l, std::sqrt(2.0) * s);
  }
}

// The area is right wherever it is a double: the cross product of edges near 1e150 overflowed,
// near 1e-150 underflowed.
TEST(GeometryScale, AreasWhereverTheyAreDoubles) {
  for (const double s : {1e150, 1e-150, 1e100, 1e-100, 1e80, 1e-80, 1e154, 1e-154}) {
    SCOPED_TRACE(s);
    const Mesh mesh = corner_triangle(s);
    const double area = std::sqrt(3.0) / 2.0 * s * s;
    expect_relative(mesh::face_area(mesh, Face(0)), area);
    expect_relative(mesh::total_area(mesh), area);
  }
  // Beyond the doubles the area rounds to inf or 0, as the plain formula gives.
  EXPECT_EQ(mesh::face_area(corner_triangle(1e300), Face(0)),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(mesh::face_area(corner_triangle(1e-300), Face(0)), 0.0);
  // A degenerate face has no area at any scale.
  const std::array<Index, 3> tri[] = {{0, 1, 2}};
  for (const double s : {1.0, 1e300, 1e-300}) {
    const Mesh line = Mesh::from_triangles({{0, 0, 0}, {s, 0, 0}, {2 * s, 0, 0}}, tri);
    EXPECT_EQ(mesh::face_area(line, Face(0)), 0.0) << s;
  }
}

// The mean of lengths near the largest double, whose sum overflows.
TEST(GeometryScale, MeanEdgeLengthOfHugeEdges) {
  const Mesh mesh = corner_triangle(1e308);
  expect_relative(mesh::edge_length_stats(mesh).mean, std::sqrt(2.0) * 1e308);
}

// The pipeline runs these everywhere: on ordinary meshes they must be the plain formulas, bit
// for bit, or results would move.
TEST(GeometryScale, OrdinaryMeshesGiveThePlainFormulasBits) {
  for (const double scale : {1.0, 1e-9, 1e9, 3.7e-30, 2.1e40}) {
    SCOPED_TRACE(scale);
    Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 4000);
    for (Vertex v : mesh.vertices()) mesh.position(v) *= scale;
    double sum = 0.0;
    for (Face f : mesh.faces()) {
      const auto v = mesh.vertices(f);
      const Eigen::Vector3d& p = mesh.position(v[0]);
      const double plain = 0.5 * (mesh.position(v[1]) - p).cross(mesh.position(v[2]) - p).norm();
      ASSERT_EQ(mesh::face_area(mesh, f), plain) << f.idx();
      sum += plain;
    }
    EXPECT_EQ(mesh::total_area(mesh), sum);
    std::vector<double> lengths;
    for (Edge e : mesh.edges()) {
      const Halfedge h = mesh.halfedge(e, 0);
      const double plain =
          (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).norm();
      ASSERT_EQ(mesh::edge_length(mesh, e), plain) << e.idx();
      lengths.push_back(plain);
    }
    double total = 0.0;
    for (double l : lengths) total += l;
    EXPECT_EQ(mesh::edge_length_stats(mesh).mean, total / static_cast<double>(lengths.size()));
    const mesh::BoundingBox box = mesh::bounding_box(mesh);
    EXPECT_EQ(box.diagonal(), (box.max - box.min).norm());
  }
}

}  // namespace
}  // namespace rectatlas
