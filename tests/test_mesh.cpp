#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/mesh.h>

#include <gtest/gtest.h>

#include "helpers.h"

namespace rectatlas {
namespace {

TEST(Mesh, SquareConnectivity) {
  const Mesh m = test::unit_square();
  EXPECT_EQ(m.num_vertices(), 4U);
  EXPECT_EQ(m.num_edges(), 5U);
  EXPECT_EQ(m.num_halfedges(), 10U);
  EXPECT_EQ(m.num_faces(), 2U);
  EXPECT_EQ(m.check_invariants(), "");
  // vertices(f) lists the triangle as it was given.
  const auto v0 = m.vertices(Face(0));
  EXPECT_EQ(v0[0], Vertex(0));
  EXPECT_EQ(v0[1], Vertex(1));
  EXPECT_EQ(v0[2], Vertex(2));
  const auto v1 = m.vertices(Face(1));
  EXPECT_EQ(v1[0], Vertex(0));
  EXPECT_EQ(v1[2], Vertex(3));
  for (Vertex v : m.vertices()) {
    EXPECT_TRUE(m.is_boundary(v));
    EXPECT_TRUE(m.is_boundary(m.halfedge(v))) << "boundary vertices point at the boundary";
  }
  EXPECT_EQ(m.valence(Vertex(0)), 3U);
  EXPECT_EQ(m.valence(Vertex(1)), 2U);
  const Halfedge diag = m.find_halfedge(Vertex(0), Vertex(2));
  ASSERT_TRUE(diag.is_valid());
  EXPECT_FALSE(m.is_boundary(m.edge(diag)));
  EXPECT_FALSE(m.find_halfedge(Vertex(1), Vertex(3)).is_valid());
  EXPECT_EQ(m.opposite(m.opposite(diag)), diag);
  EXPECT_EQ(m.from_vertex(diag), Vertex(0));
}

TEST(Mesh, ClosedTetrahedronHasNoBoundary) {
  const Mesh m = test::tetra();
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_edges(), 6U);
  for (Edge e : m.edges()) EXPECT_FALSE(m.is_boundary(e));
  for (Vertex v : m.vertices()) EXPECT_EQ(m.valence(v), 3U);
}

TEST(Mesh, CirculationVisitsOneRingCounterClockwise) {
  // A fan of 4 triangles around vertex 0 (interior).
  const std::array<Index, 3> tris[] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  const Mesh m =
      Mesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}, tris);
  std::vector<Index> ring;
  m.for_each_outgoing(Vertex(0), [&](Halfedge h) { ring.push_back(m.to_vertex(h).idx()); });
  ASSERT_EQ(ring.size(), 4U);
  // Counter-clockwise: each next neighbour follows the previous one in the fan order 1,2,3,4.
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(ring[(i + 1) % 4], ring[i] % 4 + 1);
}

TEST(Mesh, CopyHasSameConnectivity) {
  const Mesh a = test::tetra();
  const Mesh b = a;  // NOLINT(performance-unnecessary-copy-initialization)
  EXPECT_EQ(b.num_faces(), a.num_faces());
  EXPECT_EQ(b.positions(), a.positions());
  EXPECT_EQ(b.check_invariants(), "");
  EXPECT_GT(a.memory_bytes(), 0U);
}

void expect_rejected(std::vector<Eigen::Vector3d> p, std::vector<std::array<Index, 3>> t,
                     const std::string& expected) {
  try {
    (void)Mesh::from_triangles(std::move(p), t);
    FAIL() << "expected InputError: " << expected;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

TEST(Mesh, FromTrianglesRejectsWhatIsNotAManifold) {
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}};
  expect_rejected(p, {{0, 1, 7}},
                  "triangle 0: vertex index 7 out of range (the mesh has 5 vertices)");
  expect_rejected(p, {{0, 1, 1}}, "triangle 0: repeats a vertex");
  expect_rejected(p, {{0, 1, 2}, {0, 1, 3}},
                  "triangle 1: edge (0, 1) is non-manifold or inconsistently oriented (2 triangles "
                  "use it)");
  expect_rejected(p, {{0, 1, 2}, {1, 0, 3}, {1, 0, 4}},
                  "triangle 1: edge (0, 1) is non-manifold or inconsistently oriented (3 triangles "
                  "use it)");
  // Two triangles sharing only vertex 0: a bow-tie.
  const std::vector<Eigen::Vector3d> q = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  expect_rejected(q, {{0, 1, 2}, {0, 3, 4}},
                  "vertex 0: is non-manifold (more than one boundary fan meets there)");
}

}  // namespace
}  // namespace rectatlas
