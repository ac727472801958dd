// Renumbered copies of a mesh (src/mesh/renumber.h) and Phase I's independence of the input's
// numbering, which follows from clustering such a copy (src/cluster/carry.h).

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include <rectatlas/mesh/renumber.h>

namespace rectatlas {
namespace {

// The mesh with its faces and vertices shuffled, each triangle keeping its corner order.
struct Shuffled {
  Mesh mesh;
  std::vector<Index> face;    // per new face, the old one
  std::vector<Index> vertex;  // per old vertex, the new one
};

Shuffled shuffled(const Mesh& mesh, unsigned seed) {
  Shuffled s;
  s.face.resize(mesh.num_faces());
  s.vertex.resize(mesh.num_vertices());
  std::iota(s.face.begin(), s.face.end(), Index{0});
  std::iota(s.vertex.begin(), s.vertex.end(), Index{0});
  std::mt19937 rng(seed);
  std::shuffle(s.face.begin(), s.face.end(), rng);
  std::shuffle(s.vertex.begin(), s.vertex.end(), rng);
  std::vector<Eigen::Vector3d> p(mesh.num_vertices());
  for (Vertex v : mesh.vertices()) p[s.vertex[v.idx()]] = mesh.position(v);
  std::vector<std::array<Index, 3>> t;
  for (Index f : s.face) {
    const auto vs = mesh.vertices(Face(f));
    t.push_back({s.vertex[vs[0].idx()], s.vertex[vs[1].idx()], s.vertex[vs[2].idx()]});
  }
  s.mesh = Mesh::from_triangles(p, t);
  return s;
}

TEST(Renumber, SpatialOrderKeepsTrianglesAndBringsNeighboursClose) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 20000);
  const Shuffled s = shuffled(mesh, 3);
  const std::vector<Index> order = mesh::detail::spatial_order(s.mesh);
  const mesh::detail::Renumbered r = mesh::detail::renumber(s.mesh, order, true);
  ASSERT_EQ(r.mesh.num_faces(), s.mesh.num_faces());
  ASSERT_EQ(r.mesh.num_vertices(), s.mesh.num_vertices());
  EXPECT_EQ(r.mesh.check_invariants(), "");
  for (Face g : r.mesh.faces()) {
    const Face f(r.face_source[g.idx()]);
    EXPECT_EQ(r.new_face[f.idx()], g.idx());
    const auto a = r.mesh.vertices(g);
    const auto b = s.mesh.vertices(f);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.vertex_source[a[k].idx()], b[k].idx());
  }
  for (Vertex v : r.mesh.vertices())
    EXPECT_EQ(r.mesh.position(v), s.mesh.position(Vertex(r.vertex_source[v.idx()])));
  // Neighbouring faces far apart in index: most of them in the shuffle, few in spatial order.
  const auto far = [](const Mesh& m) {
    std::size_t n = 0, all = 0;
    for (Edge e : m.edges()) {
      const Face a = m.face(m.halfedge(e, 0)), b = m.face(m.halfedge(e, 1));
      if (!a.is_valid() || !b.is_valid()) continue;
      ++all;
      n += (a.idx() > b.idx() ? a.idx() - b.idx() : b.idx() - a.idx()) > 1000 ? 1 : 0;
    }
    return static_cast<double>(n) / static_cast<double>(all);
  };
  EXPECT_GT(far(s.mesh), 0.9);
  EXPECT_LT(far(r.mesh), 0.1);
}

TEST(Renumber, ClusteringDoesNotDependOnTheInputNumbering) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 20000);
  const Shuffled s = shuffled(mesh, 7);
  const cluster::Clustering a = cluster::cluster(mesh);
  const cluster::Clustering b = cluster::cluster(s.mesh);
  EXPECT_EQ(cluster::check_clustering(s.mesh, b), "");
  ASSERT_EQ(a.clusters.size(), b.clusters.size());
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  for (Index g = 0; g < s.face.size(); ++g) {
    const Index f = s.face[g];
    ASSERT_EQ(b.face_cluster[g], a.face_cluster[f]) << "face " << f;
    EXPECT_EQ(b.corner_uv[g], a.corner_uv[f]) << "face " << f;
  }
  for (std::size_t k = 0; k < a.clusters.size(); ++k) {
    EXPECT_EQ(b.clusters[k].faces.size(), a.clusters[k].faces.size());
    EXPECT_EQ(s.face[b.clusters[k].frame.centre_face.idx()], a.clusters[k].frame.centre_face.idx());
    EXPECT_TRUE(std::is_sorted(b.clusters[k].faces.begin(), b.clusters[k].faces.end()));
  }
}

}  // namespace
}  // namespace rectatlas
