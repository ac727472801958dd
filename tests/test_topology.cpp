#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>

#include "helpers.h"

namespace rectatlas {
namespace {

TEST(Topology, SquareIsADisk) {
  const mesh::Topology t = mesh::topology(test::unit_square());
  ASSERT_EQ(t.components.size(), 1U);
  EXPECT_EQ(t.components[0].euler_characteristic, 1);
  EXPECT_EQ(t.components[0].boundary_loops, 1U);
  EXPECT_EQ(t.components[0].genus, 0);
  EXPECT_EQ(t.boundary_edges, 4U);
}

TEST(Topology, TetrahedronIsASphere) {
  const mesh::Topology t = mesh::topology(test::tetra());
  ASSERT_EQ(t.components.size(), 1U);
  EXPECT_EQ(t.components[0].euler_characteristic, 2);
  EXPECT_EQ(t.boundary_loops, 0U);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, ComponentsAndLoopsOfSeveralPieces) {
  // A square, a disjoint triangle, and an isolated (dropped) vertex.
  const auto soup = test::make_soup(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {9, 9, 9}},
      {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}});
  const Mesh m = mesh::repair(soup).mesh;
  const mesh::Components c = mesh::connected_components(m);
  EXPECT_EQ(c.count, 2U);
  EXPECT_EQ(c.face_component, (std::vector<Index>{0, 0, 1}));
  const auto loops = mesh::boundary_loops(m);
  ASSERT_EQ(loops.size(), 2U);
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i)
      EXPECT_EQ(m.next(loop[i]), loop[(i + 1) % loop.size()]);
  const mesh::Topology t = mesh::topology(m);
  EXPECT_EQ(t.boundary_loops, 2U);
  EXPECT_EQ(t.boundary_edges, 7U);
}

TEST(Topology, AnnulusHasTwoLoopsAndTorusHasGenusOne) {
  const mesh::Topology cyl = mesh::topology(shapes::cylinder(12, 3));
  ASSERT_EQ(cyl.components.size(), 1U);
  EXPECT_EQ(cyl.boundary_loops, 2U);
  EXPECT_EQ(cyl.components[0].euler_characteristic, 0);
  EXPECT_EQ(cyl.genus, 0);
  const mesh::Topology tor = mesh::topology(shapes::torus(16, 8));
  EXPECT_EQ(tor.genus, 1);
  EXPECT_EQ(tor.components[0].euler_characteristic, 0);
}

}  // namespace
}  // namespace rectatlas
