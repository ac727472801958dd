// Small clusters merged into a neighbour (cluster/merge_small.h).

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cluster/cluster_state.h"
#include "cluster/growth.h"
#include "cluster/merge_small.h"
#include "helpers.h"

namespace rectatlas {
namespace {

using cluster::detail::ClusterState;

// A 24 × 24 grid of unit squares: cluster 0 left of x = 12, 1 right of it, and 2 the 2 × 2
// block [12, 14] × [10, 12] on the border, which shares 6 units of border with 1 and 2 with 0;
// flattenings where the faces are.
struct Layout {
  cluster::Clustering c;
  std::size_t small_faces = 0;
};

Layout block_on_the_border(const cluster::detail::MeshCache& cache) {
  Layout l;
  const Mesh& mesh = cache.mesh;
  l.c.face_cluster.resize(mesh.num_faces());
  l.c.corner_uv.resize(mesh.num_faces());
  for (Face f : mesh.faces()) {
    const auto p = cache.points(f);
    const Eigen::Vector3d m = (p[0] + p[1] + p[2]) / 3.0;
    const bool small = m.x() > 12.0 && m.x() < 14.0 && m.y() > 10.0 && m.y() < 12.0;
    l.c.face_cluster[f.idx()] = small ? 2 : m.x() < 12.0 ? 0 : 1;
    l.small_faces += small ? 1 : 0;
    for (int k = 0; k < 3; ++k) l.c.corner_uv[f.idx()][k] = p[k].head<2>();
  }
  l.c.edge_seam.assign(mesh.num_edges(), 0);
  l.c.by_criteria.assign(mesh.num_faces(), 1);
  return l;
}

TEST(ClusterMerge, SmallBlockJoinsTheNeighbourWithTheLongestBorder) {
  const Mesh mesh = shapes::grid(24, 24, 24.0, 24.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  Layout l = block_on_the_border(cache);
  ASSERT_EQ(l.small_faces, 8U);
  // Below the bound only the block (area 4; the halves have 284 and 288).
  EXPECT_EQ(
      cluster::detail::merge_small_clusters(
          ClusterState{cache, l.c.face_cluster, l.c.corner_uv, l.c.edge_seam, l.c.by_criteria}, 4.0,
          10.0),
      1U);
  std::size_t right = 0, unmarked = 0;
  for (Face f : mesh.faces()) {
    const auto p = cache.points(f);
    const double x = (p[0] + p[1] + p[2]).x() / 3.0;
    EXPECT_EQ(l.c.face_cluster[f.idx()], x < 12.0 ? 0U : 1U) << "face " << f.idx();
    right += l.c.face_cluster[f.idx()] == 1 ? 1 : 0;
    unmarked += l.c.by_criteria[f.idx()] == 0 ? 1 : 0;
    // On a flat grid the continued flattening is the faces' own positions.
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((l.c.corner_uv[f.idx()][k] - p[k].head<2>()).norm(), 1e-6) << "face " << f.idx();
  }
  EXPECT_EQ(right, 576U);
  EXPECT_GE(unmarked, l.small_faces);
  // Nothing is small any more.
  EXPECT_EQ(
      cluster::detail::merge_small_clusters(
          ClusterState{cache, l.c.face_cluster, l.c.corner_uv, l.c.edge_seam, l.c.by_criteria}, 4.0,
          10.0),
      0U);
}

TEST(ClusterMerge, SeamedAndLargeClustersStay) {
  const Mesh mesh = shapes::grid(24, 24, 24.0, 24.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  Layout l = block_on_the_border(cache);
  const std::vector<Index> before = l.c.face_cluster;
  // A bound below the block's area: nothing is small.
  EXPECT_EQ(
      cluster::detail::merge_small_clusters(
          ClusterState{cache, l.c.face_cluster, l.c.corner_uv, l.c.edge_seam, l.c.by_criteria}, 4.0,
          3.9),
      0U);
  EXPECT_EQ(l.c.face_cluster, before);
  // A seam inside the block: it keeps its cut flattening and stays.
  for (Edge e : mesh.edges()) {
    const Face f = mesh.face(mesh.halfedge(e, 0)), g = mesh.face(mesh.halfedge(e, 1));
    if (f.is_valid() && g.is_valid() && l.c.face_cluster[f.idx()] == 2 &&
        l.c.face_cluster[g.idx()] == 2) {
      l.c.edge_seam[e.idx()] = 1;
      break;
    }
  }
  EXPECT_EQ(
      cluster::detail::merge_small_clusters(
          ClusterState{cache, l.c.face_cluster, l.c.corner_uv, l.c.edge_seam, l.c.by_criteria}, 4.0,
          10.0),
      0U);
  EXPECT_EQ(l.c.face_cluster, before);
}

TEST(ClusterMerge, BadFractionIsRejected) {
  cluster::ClusterOptions o;
  o.borders.merge_below = 1.5;
  test::expect_usage_error([&] { (void)cluster::cluster(shapes::cube(2), o); },
                           "cluster options: merge_below 1.5 must be in [0, 1]");
}

#if !RECTATLAS_TEST_ASAN
std::size_t under(const cluster::Clustering& c, std::size_t faces) {
  return static_cast<std::size_t>(std::count_if(
      c.clusters.begin(), c.clusters.end(), [&](const auto& k) { return k.faces.size() < faces; }));
}

TEST(ClusterMerge, DragonLosesItsSmallestClusters) {
  // Measured: 432 clusters, 43 of under 20 faces, without merging; 48 merged at 0.1 of the
  // median area, leaving 384 clusters, 5 of under 20 faces.
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/dragon.obj").mesh;
  cluster::ClusterOptions o;
  o.borders.merge_below = 0.0;
  const cluster::Clustering kept = cluster::cluster(mesh, o);
  const cluster::Clustering merged = cluster::cluster(mesh);
  EXPECT_EQ(cluster::check_clustering(mesh, merged), "");
  EXPECT_EQ(kept.stats.clusters_merged, 0U);
  EXPECT_GT(merged.stats.clusters_merged, 30U);
  EXPECT_EQ(merged.clusters.size() + merged.stats.clusters_merged, kept.clusters.size());
  EXPECT_GT(under(kept, 20), 30U);
  EXPECT_LT(under(merged, 20), 10U);
  for (const auto& k : merged.clusters) EXPECT_FALSE(k.faces.empty());
}
#endif

}  // namespace
}  // namespace rectatlas
