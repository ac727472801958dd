// Catmull–Clark refinement of atlas quad meshes with OpenSubdiv (pde/catmull_clark.h).

#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>
#include <rectatlas/pde/catmull_clark.h>
#include <rectatlas/pde/quad_mesh.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "helpers.h"

namespace rectatlas {
namespace {

pde::QuadMeshResult quads_of(const Mesh& input, int resolution, bool split) {
  AtlasOptions o;
  o.chart.resolution = resolution;
  const AtlasResult made = make_atlas(input, o);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  pde::QuadMeshOptions q;
  q.split_ngons = split;
  return pde::quad_mesh(g, g.positions, q);
}

mesh::Topology topology_of(const PolygonMesh& q) {
  TriangulatedPolygons t = triangulate(q);
  return mesh::topology(Mesh::from_triangles(std::move(t.positions), t.triangles));
}

double mean_edge(const PolygonMesh& m) {
  double sum = 0.0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const auto v = m.face(f);
    for (std::size_t c = 0; c < v.size(); ++c)
      sum += (m.positions[v[c]] - m.positions[v[(c + 1) % v.size()]]).norm();
  }
  return sum / static_cast<double>(m.face_vertices.size());
}

TEST(CatmullClark, KeepsTopologyAndQuadruplesTheQuads) {
  struct Case {
    Mesh mesh;
    long genus;
    std::size_t loops;
  };
  const Case cases[] = {{shapes::torus(48, 24, 1.0, 0.4), 1, 0},
                        {shapes::cylinder(48, 16, 1.0, 2.0), 0, 2}};
  for (const Case& c : cases)
    for (const bool split : {true, false}) {
      const pde::QuadMeshResult q = quads_of(c.mesh, 64, split);
      pde::CatmullClarkOptions o;
      o.levels = 2;
      const pde::CatmullClarkResult r = pde::catmull_clark(q.mesh, o);
      // Level 1 turns each n-gon into n quads, level 2 each quad into 4.
      EXPECT_EQ(r.mesh.num_faces(), 4 * q.mesh.face_vertices.size());
      for (std::size_t f = 0; f < r.mesh.num_faces(); ++f) ASSERT_EQ(r.mesh.face_size(f), 4u);
      const mesh::Topology t = topology_of(r.mesh);
      EXPECT_EQ(t.genus, c.genus);
      EXPECT_EQ(t.boundary_loops, c.loops);
      EXPECT_EQ(t.components.size(), 1u);
    }
}

TEST(CatmullClark, LimitIsNearTheRefinedMeshAndOnTheSphere) {
  const pde::QuadMeshResult q = quads_of(shapes::sphere(48, 24), 64, true);
  pde::CatmullClarkOptions o;
  o.levels = 2;
  o.limit = true;
  const pde::CatmullClarkResult r = pde::catmull_clark(q.mesh, o);
  ASSERT_EQ(r.normals.size(), r.mesh.num_vertices());
  ASSERT_EQ(r.refined_positions.size(), r.mesh.num_vertices());
  const double h = mean_edge(r.mesh);
  double far_from_refined = 0.0, off_sphere = 0.0, normal_error = 0.0, normal_sum = 0.0;
  for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v) {
    const Eigen::Vector3d& x = r.mesh.positions[v];
    far_from_refined = std::max(far_from_refined, (x - r.refined_positions[v]).norm());
    off_sphere = std::max(off_sphere, std::abs(x.norm() - 1.0));
    normal_error = std::max(normal_error, (r.normals[v] - x.normalized()).norm());
    normal_sum += (r.normals[v] - x.normalized()).norm();
  }
  // The limit of a refined control point lies within a fraction of an edge of it.
  EXPECT_LT(far_from_refined, 0.5 * h);
  // The quad mesh's vertices are on the sphere's 48 × 24 tessellation; Catmull–Clark shrinks
  // towards the centre by O(h²) of the quad mesh's edges (h ≈ 0.05 here: 0.0063 measured).
  const double h0 = mean_edge(q.mesh);
  EXPECT_LT(off_sphere, 3.0 * h0 * h0);
  // Limit normals are outward (the samples lie on a 48 × 24 polyhedron: 0.5° on average
  // measured); at the few vertices of valence 2 (the face mean there) within 6°.
  EXPECT_LT(normal_sum / static_cast<double>(r.mesh.num_vertices()), 0.02);
  EXPECT_LT(normal_error, 0.1);
}

// The refinement written out agrees with OpenSubdiv's (the limit path refines with OpenSubdiv and
// keeps its refined positions): the same vertices to round-off and the same quads; and it does
// not depend on the thread count.
TEST(CatmullClark, ByHandMatchesOpenSubdiv) {
  const Mesh shapes_[] = {shapes::torus(48, 24, 1.0, 0.4), shapes::cylinder(48, 16, 1.0, 2.0)};
  for (const Mesh& shape : shapes_)
    for (const bool split : {true, false}) {
      const pde::QuadMeshResult q = quads_of(shape, 64, split);
      pde::CatmullClarkOptions o;
      o.levels = 2;
      pde::CatmullClarkResult hand;
      mesh::in_arena(1, [&] { hand = pde::catmull_clark(q.mesh, o); });
      pde::CatmullClarkResult two;
      mesh::in_arena(2, [&] { two = pde::catmull_clark(q.mesh, o); });
      EXPECT_EQ(two.mesh.positions, hand.mesh.positions);
      EXPECT_EQ(two.mesh.face_vertices, hand.mesh.face_vertices);
      o.limit = true;
      const pde::CatmullClarkResult osd = pde::catmull_clark(q.mesh, o);
      ASSERT_EQ(osd.refined_positions.size(), hand.mesh.num_vertices());
      // OpenSubdiv numbers its edges its own way: match the vertices by position (a grid of
      // 1e-9, far below the 1e-3 between vertices here), then the quads as vertex cycles.
      std::map<std::array<long long, 3>, std::uint32_t> by_position;
      const auto key = [](const Eigen::Vector3d& x) {
        return std::array<long long, 3>{std::llround(x.x() * 1e9), std::llround(x.y() * 1e9),
                                        std::llround(x.z() * 1e9)};
      };
      for (std::size_t v = 0; v < hand.mesh.num_vertices(); ++v)
        by_position.emplace(key(hand.mesh.positions[v]), static_cast<std::uint32_t>(v));
      ASSERT_EQ(by_position.size(), hand.mesh.num_vertices());
      std::vector<std::uint32_t> to_hand(osd.refined_positions.size());
      double worst = 0.0;
      for (std::size_t v = 0; v < to_hand.size(); ++v) {
        const auto it = by_position.find(key(osd.refined_positions[v]));
        ASSERT_NE(it, by_position.end()) << v;
        to_hand[v] = it->second;
        worst =
            std::max(worst, (osd.refined_positions[v] - hand.mesh.positions[it->second]).norm());
      }
      EXPECT_LT(worst, 1e-12);
      const auto cycles = [](const PolygonMesh& m, const std::vector<std::uint32_t>* map) {
        std::set<std::vector<std::uint32_t>> out;
        for (std::size_t f = 0; f < m.num_faces(); ++f) {
          std::vector<std::uint32_t> c(m.face(f).begin(), m.face(f).end());
          if (map != nullptr)
            for (std::uint32_t& v : c) v = (*map)[v];
          std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
          out.insert(c);
        }
        return out;
      };
      EXPECT_EQ(cycles(osd.mesh, &to_hand), cycles(hand.mesh, nullptr));
    }
}

TEST(CatmullClark, BadInputIsRefused) {
  PolygonMesh m;
  pde::CatmullClarkOptions o;
  test::expect_usage_error([&] { pde::catmull_clark(m, o); },
                           "catmull-clark: the mesh has no faces");
  m.positions = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  const std::array<std::uint32_t, 3> bad{0, 1, 7};
  m.add_face(bad);
  test::expect_usage_error([&] { pde::catmull_clark(m, o); },
                           "catmull-clark: corner 2 names vertex 7 of 3");
  o.levels = 0;
  test::expect_usage_error([&] { pde::catmull_clark(m, o); },
                           "catmull-clark: levels must be in 1 … 6 (got 0)");
}

}  // namespace
}  // namespace rectatlas
