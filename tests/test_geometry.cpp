#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <numbers>

#include "helpers.h"

namespace rectatlas {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Geometry, AreaNormalAndLengths) {
  const Mesh m = test::unit_square();
  EXPECT_DOUBLE_EQ(mesh::face_area(m, Face(0)), 0.5);
  EXPECT_EQ(mesh::face_normal(m, Face(0)), Eigen::Vector3d::UnitZ());
  EXPECT_DOUBLE_EQ(mesh::total_area(m), 1.0);
  const mesh::EdgeLengthStats s = mesh::edge_length_stats(m);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(s.median, 1.0);
  EXPECT_NEAR(s.mean, (4.0 + std::sqrt(2.0)) / 5.0, 1e-15);
  const mesh::BoundingBox box = mesh::bounding_box(m);
  EXPECT_EQ(box.min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(box.max, Eigen::Vector3d(1, 1, 0));
  EXPECT_DOUBLE_EQ(box.diagonal(), std::sqrt(2.0));
}

TEST(Geometry, CubeDihedralsNormalsAndCurvature) {
  const Mesh m = shapes::cube(2);
  EXPECT_NEAR(mesh::total_area(m), 24.0, 1e-12);
  int sharp = 0;
  for (Edge e : m.edges()) {
    const double a = mesh::dihedral_angle(m, e);
    if (std::abs(a) < 1e-12) continue;
    EXPECT_NEAR(a, kPi / 2, 1e-12) << "cube edges are convex right angles";
    ++sharp;
  }
  EXPECT_EQ(sharp, 12 * 2);
  const auto normals = mesh::vertex_normals(m);
  const auto gauss = mesh::gaussian_curvature(m);
  const auto mean = mesh::mean_curvature(m);
  double total_k = 0.0;
  const auto area3 = [&](Vertex v) {
    double a = 0.0;
    m.for_each_outgoing(v, [&](Halfedge h) {
      if (!m.is_boundary(h)) a += mesh::face_area(m, m.face(h)) / 3.0;
    });
    return a;
  };
  for (Vertex v : m.vertices()) {
    const Eigen::Vector3d p = m.position(v);
    total_k += gauss[v.idx()] * area3(v);
    if (p.cwiseAbs().minCoeff() == 1.0) {  // a corner
      EXPECT_NEAR((normals[v.idx()] - p.normalized()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(gauss[v.idx()] * area3(v), kPi / 2, 1e-12);
    }
    if (p.cwiseAbs().maxCoeff() == 1.0 && (p.cwiseAbs().array() == 1.0).count() == 1) {
      EXPECT_NEAR(mean[v.idx()], 0.0, 1e-12) << "face centres are flat";
    }
  }
  EXPECT_NEAR(total_k, 4 * kPi, 1e-9) << "Gauss-Bonnet: 2 pi chi with chi = 2";
}

TEST(Geometry, GaussBonnetOnATorus) {
  const Mesh m = shapes::torus(40, 20);
  const auto k = mesh::gaussian_curvature(m);
  std::vector<double> area(m.num_vertices(), 0.0);
  for (Face f : m.faces())
    for (Vertex v : m.vertices(f)) area[v.idx()] += mesh::face_area(m, f) / 3.0;
  double total = 0.0;
  for (Vertex v : m.vertices()) total += k[v.idx()] * area[v.idx()];
  EXPECT_NEAR(total, 0.0, 1e-9);
}

TEST(Geometry, FlatGridHasNoCurvature) {
  const Mesh m = shapes::grid(6, 4, 3.0, 2.0);
  const auto k = mesh::gaussian_curvature(m);
  const auto h = mesh::mean_curvature(m);
  for (Vertex v : m.vertices()) {
    if (m.is_boundary(v)) continue;
    EXPECT_NEAR(k[v.idx()], 0.0, 1e-9);
    EXPECT_NEAR(h[v.idx()], 0.0, 1e-12);
  }
  for (Edge e : m.edges()) EXPECT_NEAR(mesh::dihedral_angle(m, e), 0.0, 1e-12);
}

}  // namespace
}  // namespace rectatlas
