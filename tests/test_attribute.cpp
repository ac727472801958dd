#include <rectatlas/mesh/mesh.h>

#include <gtest/gtest.h>

#include "helpers.h"

namespace rectatlas {
namespace {

TEST(Attribute, CopiesShareStorageAndDefaultsFillNewElements) {
  Mesh m = test::unit_square();
  auto a = m.add_vertex_attribute<float>(2.5F);
  auto alias = a;
  alias[Vertex(1)] = 9.0F;
  EXPECT_EQ(a[Vertex(1)], 9.0F);
  EXPECT_EQ(a[Vertex(0)], 2.5F);
  EXPECT_EQ(a.size(), m.num_vertices());
  auto faces = m.add_face_attribute<std::uint32_t>(3);
  m.split_face(Face(1), {1.0 / 3, 1.0 / 3, 1.0 / 3});
  EXPECT_EQ(a.size(), m.num_vertices());
  EXPECT_EQ(faces.size(), m.num_faces());
  EXPECT_EQ(faces.values(), std::vector<std::uint32_t>(m.num_faces(), 3));
}

TEST(Attribute, DroppedAttributesAreForgotten) {
  Mesh m = test::unit_square();
  { auto temp = m.add_vertex_attribute<double>(1.0); }
  auto kept = m.add_vertex_attribute<double>(4.0);
  m.split_edge(Edge(0), 0.5);
  EXPECT_EQ(kept.size(), m.num_vertices());
  EXPECT_EQ(kept[Vertex(4)], 4.0);
  EXPECT_TRUE((Attribute<Vertex, int>().empty()));
}

}  // namespace
}  // namespace rectatlas
