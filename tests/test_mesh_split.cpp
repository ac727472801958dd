#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/refine.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>

#include "helpers.h"

namespace rectatlas {
namespace {

// Every face's normal is unchanged (the surface is the same) and areas add up.
void expect_same_surface(const Mesh& m, double area, const Eigen::Vector3d& normal) {
  EXPECT_NEAR(mesh::total_area(m), area, 1e-12);
  for (Face f : m.faces()) {
    EXPECT_GT(mesh::face_area(m, f), 0.0);
    EXPECT_NEAR((mesh::face_normal(m, f) - normal).norm(), 0.0, 1e-12);
  }
}

TEST(MeshSplit, InteriorEdgeKeepsSurfaceAndAttributes) {
  Mesh m = test::unit_square();
  auto vtemp = m.add_vertex_attribute<double>(0.0);
  auto vid = m.add_vertex_attribute<int>(-1);
  auto fid = m.add_face_attribute<int>(-1);
  auto eid = m.add_edge_attribute<int>(-1);
  auto uv = m.add_halfedge_attribute<Eigen::Vector2d>(Eigen::Vector2d::Zero());
  for (Vertex v : m.vertices()) {
    vtemp[v] = 10.0 * v.idx();
    vid[v] = static_cast<int>(v.idx());
  }
  for (Face f : m.faces()) fid[f] = 100 + static_cast<int>(f.idx());
  // Corner UV = the xy position, so interpolated corners must equal the new vertex's position.
  for (Halfedge h : m.halfedges())
    if (!m.is_boundary(h)) uv[h] = m.position(m.to_vertex(h)).head<2>();
  const Halfedge diag = m.find_halfedge(Vertex(0), Vertex(2));
  const Edge e = m.edge(diag);
  eid[e] = 7;
  const Halfedge h0 = m.halfedge(e, 0);
  const Vertex a = m.from_vertex(h0), b = m.to_vertex(h0);

  const Vertex mid = m.split_edge(e, 0.25);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_vertices(), 5U);
  EXPECT_EQ(m.num_edges(), 8U);
  EXPECT_EQ(m.num_faces(), 4U);
  const Eigen::Vector3d expected = 0.75 * m.position(a) + 0.25 * m.position(b);
  EXPECT_NEAR((m.position(mid) - expected).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(vtemp[mid], 0.75 * vtemp[a] + 0.25 * vtemp[b]);
  EXPECT_EQ(vid[mid], static_cast<int>(a.idx())) << "integers are copied, not blended";
  EXPECT_EQ(m.from_vertex(m.halfedge(e, 0)), a);
  EXPECT_EQ(m.to_vertex(m.halfedge(e, 0)), mid);
  EXPECT_EQ(m.valence(mid), 4U);
  int kept_edge_ids = 0;
  for (Edge x : m.edges()) kept_edge_ids += eid[x] == 7 ? 1 : 0;
  EXPECT_EQ(kept_edge_ids, 2) << "both halves keep the edge attribute";
  for (Face f : m.faces()) EXPECT_TRUE(fid[f] == 100 || fid[f] == 101);
  for (Halfedge h : m.halfedges()) {
    if (m.is_boundary(h)) continue;
    EXPECT_NEAR((uv[h] - m.position(m.to_vertex(h)).head<2>()).norm(), 0.0, 1e-15)
        << "corner attribute at halfedge " << h.idx();
  }
  expect_same_surface(m, 1.0, Eigen::Vector3d::UnitZ());
}

TEST(MeshSplit, BoundaryEdgeKeepsBoundaryConvention) {
  Mesh m = test::unit_square();
  const Halfedge h = m.find_halfedge(Vertex(0), Vertex(1));
  ASSERT_TRUE(h.is_valid());
  const Vertex mid = m.split_edge(m.edge(h), 0.5);
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_TRUE(m.is_boundary(mid));
  EXPECT_TRUE(m.is_boundary(m.halfedge(mid)));
  EXPECT_EQ(m.num_faces(), 3U);
  const auto loops = mesh::boundary_loops(m);
  ASSERT_EQ(loops.size(), 1U);
  EXPECT_EQ(loops[0].size(), 5U);
  expect_same_surface(m, 1.0, Eigen::Vector3d::UnitZ());
}

TEST(MeshSplit, RepeatedSplitsOnClosedMeshKeepTopology) {
  Mesh m = test::tetra();
  const double area = mesh::total_area(m);
  for (int i = 0; i < 20; ++i) {
    m.split_edge(Edge(static_cast<Index>(i % m.num_edges())), 0.3);
    m.split_face(Face(static_cast<Index>((7 * i) % m.num_faces())), {0.2, 0.3, 0.5});
  }
  EXPECT_EQ(m.check_invariants(), "");
  const mesh::Topology t = mesh::topology(m);
  ASSERT_EQ(t.components.size(), 1U);
  EXPECT_EQ(t.components[0].euler_characteristic, 2);
  EXPECT_EQ(t.boundary_loops, 0U);
  EXPECT_NEAR(mesh::total_area(m), area, 1e-12);
}

TEST(MeshSplit, FaceSplitInterpolatesCorners) {
  Mesh m = test::unit_square();
  auto uv = m.add_halfedge_attribute<Eigen::Vector2d>(Eigen::Vector2d::Zero());
  auto fid = m.add_face_attribute<int>(0);
  for (Halfedge h : m.halfedges())
    if (!m.is_boundary(h)) uv[h] = m.position(m.to_vertex(h)).head<2>();
  fid[Face(0)] = 5;
  const Vertex c = m.split_face(Face(0), {0.2, 0.3, 0.5});
  EXPECT_EQ(m.check_invariants(), "");
  EXPECT_EQ(m.num_faces(), 4U);
  EXPECT_EQ(m.valence(c), 3U);
  int fives = 0;
  for (Face f : m.faces()) fives += fid[f] == 5 ? 1 : 0;
  EXPECT_EQ(fives, 3);
  for (Halfedge h : m.halfedges()) {
    if (m.is_boundary(h)) continue;
    EXPECT_NEAR((uv[h] - m.position(m.to_vertex(h)).head<2>()).norm(), 0.0, 1e-15);
  }
  expect_same_surface(m, 1.0, Eigen::Vector3d::UnitZ());
}

TEST(MeshSplit, InvalidArgumentsAreRejected) {
  Mesh m = test::unit_square();
  EXPECT_THROW(m.split_edge(Edge(0), 0.0), UsageError);
  EXPECT_THROW(m.split_edge(Edge(0), 1.0), UsageError);
  EXPECT_THROW(m.split_edge(Edge(99), 0.5), UsageError);
  EXPECT_THROW(m.split_face(Face(0), {0.5, 0.5, 0.0}), UsageError);
  EXPECT_THROW(m.split_face(Face(9), {0.2, 0.3, 0.5}), UsageError);
  EXPECT_EQ(m.num_vertices(), 4U) << "a rejected split changes nothing";
}

TEST(MeshRefine, LongEdgesAreBisectedAndTheSurfaceStays) {
  // A 10 x 1 x 1 box of 12 triangles: every edge ends at most 0.5 long, the area and the
  // bounding box stay, the mesh stays closed and valid, and the same call gives the same mesh.
  Mesh box = shapes::cube(1);
  for (Vertex v : box.vertices())
    box.position(v) = box.position(v).cwiseProduct(Eigen::Vector3d(5.0, 0.5, 0.5));
  const double area = mesh::total_area(box);
  Mesh a = box, b = box;
  const mesh::RefineResult r = mesh::bisect_long_edges(a, {0.5});
  mesh::bisect_long_edges(b, {0.5});
  EXPECT_FALSE(r.stopped);
  EXPECT_GT(r.edges_split, 0U);
  EXPECT_EQ(a.check_invariants(), "");
  EXPECT_NEAR(mesh::total_area(a), area, 1e-9 * area);
  EXPECT_LE(mesh::edge_length_stats(a).max, 0.5);
  EXPECT_EQ(mesh::topology(a).boundary_loops, 0U);
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  for (Vertex v : a.vertices()) EXPECT_EQ(a.position(v), b.position(v));
  // Longest first keeps angles: no face ends thinner than the thinnest face of the input.
  double thinnest = 1.0;
  for (Face f : a.faces()) {
    const double longest = mesh::longest_edge(a, f);
    thinnest = std::min(thinnest, 2.0 * mesh::face_area(a, f) / (longest * longest));
  }
  EXPECT_GT(thinnest, 0.09);  // the input's faces: 2 * 5 / (10.05^2) = 0.099 on the long sides
  Mesh untouched = box;
  EXPECT_EQ(mesh::bisect_long_edges(untouched, {100.0}).edges_split, 0U);
  EXPECT_THROW(mesh::bisect_long_edges(untouched, {0.0}), UsageError);
  EXPECT_THROW(mesh::bisect_long_edges(untouched, {0.5, 11}), UsageError);
}

TEST(MeshRefine, StopsAtTheFaceLimitWithTheLongestEdgesSplitFirst) {
  // Asked for edges 1000 times shorter than a unit square's, the bisection stops at the limit
  // instead of growing a million faces, and what is left is no longer than a split would halve:
  // longest first, so every remaining edge is at most twice the shortest of the longest ones.
  Mesh square = test::unit_square();
  const mesh::RefineResult r = mesh::bisect_long_edges(square, {0.001, 1000});
  EXPECT_TRUE(r.stopped);
  EXPECT_LE(square.num_faces(), 1000U);
  EXPECT_GE(square.num_faces(), 998U);
  EXPECT_EQ(square.check_invariants(), "");
  EXPECT_NEAR(mesh::total_area(square), 1.0, 1e-12);
  EXPECT_NEAR(mesh::edge_length_stats(square).max, r.longest_left, 1e-12);
  EXPECT_GT(r.longest_left, 0.001);
  EXPECT_LT(r.longest_left, 0.2);
  EXPECT_EQ(mesh::refine_face_budget(10), mesh::kRefineFloor);
  EXPECT_EQ(mesh::refine_face_budget(100000), 400000U);
}

TEST(MeshRefine, TheSameRefinementAtAnyScale) {
  // A mesh and its copies scaled by 1e-4 and 1e3 (each coordinate rounded anew) bisected at the
  // same ratio split the same edges in the same order: same connectivity, positions scaled.
  const Mesh base = shapes::make_shape(shapes::Shape::kCreature, 2000);
  for (const double s : {1e-4, 1e3}) {
    Mesh a = base, b = base;
    for (Vertex v : b.vertices()) b.position(v) *= s;
    const mesh::RefineResult ra = mesh::bisect_long_edges(a, {0.02});
    const mesh::RefineResult rb = mesh::bisect_long_edges(b, {0.02 * s});
    EXPECT_GT(ra.edges_split, 100U);
    ASSERT_EQ(ra.edges_split, rb.edges_split) << s;
    ASSERT_EQ(a.num_faces(), b.num_faces());
    for (Face f : a.faces()) ASSERT_EQ(a.vertices(f), b.vertices(f)) << s;
    for (Vertex v : a.vertices())
      ASSERT_LT((a.position(v) * s - b.position(v)).norm(), 1e-12 * s) << s;
  }
}

TEST(MeshSubdivide, MidpointSubdivisionKeepsTheSurface) {
  const Mesh torus = shapes::make_shape(shapes::Shape::kTorus, 1000);
  const Mesh terrain = shapes::make_shape(shapes::Shape::kTerrain, 1000);
  for (const Mesh* m : {&torus, &terrain}) {
    const Mesh s = mesh::subdivide_midpoint(*m);
    ASSERT_EQ(s.num_faces(), 4 * m->num_faces());
    ASSERT_EQ(s.num_vertices(), m->num_vertices() + m->num_edges());
    EXPECT_NEAR(mesh::total_area(s), mesh::total_area(*m), 1e-12 * mesh::total_area(*m));
    const mesh::Topology a = mesh::topology(*m), b = mesh::topology(s);
    ASSERT_EQ(b.components.size(), a.components.size());
    EXPECT_EQ(b.components[0].euler_characteristic, a.components[0].euler_characteristic);
    EXPECT_EQ(b.components[0].boundary_loops, a.components[0].boundary_loops);
    for (Face f : m->faces()) {
      // The four faces of f lie in its plane, with its orientation, and share its area.
      double area = 0.0;
      for (Index i = 0; i < 4; ++i) {
        const Face g(4 * f.idx() + i);
        area += mesh::face_area(s, g);
        EXPECT_NEAR((mesh::face_normal(s, g) - mesh::face_normal(*m, f)).norm(), 0.0, 1e-9);
      }
      EXPECT_NEAR(area, mesh::face_area(*m, f), 1e-12);
      EXPECT_EQ(s.vertices(Face(4 * f.idx()))[0], m->vertices(f)[0]);
    }
    for (Vertex v : m->vertices()) EXPECT_EQ(s.position(v), m->position(v));
    for (Edge e : m->edges()) {
      const Halfedge h = m->halfedge(e, 0);
      const Eigen::Vector3d mid =
          0.5 * (m->position(m->from_vertex(h)) + m->position(m->to_vertex(h)));
      EXPECT_EQ(s.position(Vertex(static_cast<Index>(m->num_vertices() + e.idx()))), mid);
    }
  }
}

}  // namespace
}  // namespace rectatlas
