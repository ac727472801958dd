// The chart-ordered copy Phase II works on (src/chart/order_by_chart.h).

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>

#include "chart/order_by_chart.h"

namespace rectatlas {
namespace {

TEST(OrderByChart, SameTrianglesAndClusteringChartByChart) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 20000);
  cluster::Clustering c = cluster::cluster(mesh);
  ASSERT_GT(c.clusters.size(), 4u);
  // A seam on some edge inside a cluster, to see it carried to the same vertex pair.
  Edge seam;
  for (Edge e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e, 0);
    if (!mesh.is_boundary(h) && !mesh.is_boundary(mesh.opposite(h)) &&
        c.face_cluster[mesh.face(h).idx()] == c.face_cluster[mesh.face(mesh.opposite(h)).idx()] &&
        c.face_cluster[mesh.face(h).idx()] == 3) {
      seam = e;
      break;
    }
  }
  ASSERT_TRUE(seam.is_valid());
  {
    const chart::detail::ChartOrderedMesh o = chart::detail::order_by_chart(mesh, c);
    EXPECT_EQ(cluster::check_clustering(o.mesh, o.clustering), "");
  }
  c.edge_seam[seam.idx()] = 1;

  const chart::detail::ChartOrderedMesh o = chart::detail::order_by_chart(mesh, c);
  ASSERT_EQ(o.mesh.num_vertices(), mesh.num_vertices());
  ASSERT_EQ(o.mesh.num_faces(), mesh.num_faces());
  ASSERT_EQ(o.source.size(), mesh.num_faces());
  std::vector<int> hit(mesh.num_faces(), 0);
  for (Face g : o.mesh.faces()) {
    const Face f = o.source[g.idx()];
    ++hit[f.idx()];
    EXPECT_EQ(o.mesh.vertices(g), mesh.vertices(f)) << "face " << g.idx();
    EXPECT_EQ(o.clustering.face_cluster[g.idx()], c.face_cluster[f.idx()]);
    EXPECT_EQ(o.clustering.corner_uv[g.idx()], c.corner_uv[f.idx()]);
    EXPECT_EQ(o.clustering.by_criteria[g.idx()], c.by_criteria[f.idx()]);
    // Chart by chart, and in the old order within a chart.
    if (g.idx() > 0) {
      const Index prev = o.clustering.face_cluster[g.idx() - 1];
      EXPECT_LE(prev, o.clustering.face_cluster[g.idx()]);
      if (prev == o.clustering.face_cluster[g.idx()]) {
        EXPECT_LT(o.source[g.idx() - 1].idx(), f.idx());
      }
    }
  }
  for (int n : hit) ASSERT_EQ(n, 1);
  for (Vertex v : mesh.vertices()) EXPECT_EQ(o.mesh.position(v), mesh.position(v));

  std::size_t seams = 0;
  for (Edge e : o.mesh.edges())
    if (o.clustering.edge_seam[e.idx()] != 0) {
      ++seams;
      const Halfedge h = o.mesh.halfedge(e, 0);
      const Halfedge old = mesh.find_halfedge(o.mesh.from_vertex(h), o.mesh.to_vertex(h));
      EXPECT_EQ(mesh.edge(old), seam);
    }
  EXPECT_EQ(seams, 1u);

  ASSERT_EQ(o.clustering.clusters.size(), c.clusters.size());
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const cluster::Cluster& a = c.clusters[k];
    const cluster::Cluster& b = o.clustering.clusters[k];
    ASSERT_EQ(b.faces.size(), a.faces.size());
    for (Face g : b.faces) EXPECT_EQ(o.clustering.face_cluster[g.idx()], k);
    EXPECT_TRUE(std::is_sorted(b.faces.begin(), b.faces.end()));
    EXPECT_EQ(o.source[b.frame.centre_face.idx()], a.frame.centre_face);
    EXPECT_EQ(b.area, a.area);
  }
}

}  // namespace
}  // namespace rectatlas
