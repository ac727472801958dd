// Junction moves (cluster/move_junctions.h): where three clusters meet, the meeting point moves
// to where the three are closer to rectangles.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "cluster/cluster_state.h"
#include "cluster/growth.h"
#include "cluster/move_junctions.h"
#include "helpers.h"

namespace rectatlas {
namespace {

using cluster::detail::ClusterState;
using cluster::detail::Uv3;

// A 24 × 24 grid of unit squares: cluster 0 left of x = 12, and the right half cut between
// cluster 1 above and 2 below by `below(x, y)` at face centroids; flattenings where the faces are.
cluster::Clustering three_clusters(const cluster::detail::MeshCache& cache,
                                   const std::function<bool(double, double)>& below) {
  cluster::Clustering c;
  const Mesh& mesh = cache.mesh;
  c.face_cluster.resize(mesh.num_faces());
  c.corner_uv.resize(mesh.num_faces());
  for (Face f : mesh.faces()) {
    const auto p = cache.points(f);
    const Eigen::Vector3d centre = (p[0] + p[1] + p[2]) / 3.0;
    c.face_cluster[f.idx()] = centre.x() < 12.0 ? 0 : below(centre.x(), centre.y()) ? 2 : 1;
    for (int k = 0; k < 3; ++k) c.corner_uv[f.idx()][k] = p[k].head<2>();
  }
  c.edge_seam.assign(mesh.num_edges(), 0);
  c.by_criteria.assign(mesh.num_faces(), 1);
  return c;
}

// The area of cluster k's flattening over the area of its bounding box.
double rectangularity(const cluster::Clustering& c, Index k) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  double area = 0.0;
  for (std::size_t f = 0; f < c.face_cluster.size(); ++f) {
    if (c.face_cluster[f] != k) continue;
    const Uv3& u = c.corner_uv[f];
    for (const auto& x : u) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const Eigen::Vector2d e1 = u[1] - u[0], e2 = u[2] - u[0];
    area += 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
  }
  const Eigen::Vector2d extent = hi - lo;
  return area / (extent.x() * extent.y());
}

std::string check(const Mesh& mesh, cluster::Clustering c) {
  c.clusters.assign(3, {});
  for (Face f : mesh.faces()) c.clusters[c.face_cluster[f.idx()]].faces.push_back(f);
  return cluster::check_clustering(mesh, c);
}

TEST(ClusterJunctions, SlantedJunctionSlidesToTheCorner) {
  // The border between clusters 1 and 2 runs from the junction at (12, 18) down to (24, 12):
  // neither is a rectangle (2 fills 0.83 of its box). The junction moves down by about an
  // eighth of the smaller cluster's side, to (12, 17); the new border from (24, 12) to there
  // is a shortest edge path, and the one the grid's diagonals allow runs along y = 12 and then
  // up x = 12 beside the border with cluster 0, so the three clusters are rectangles meeting
  // at (12, 12) after one move, and the next pass finds nothing to gain.
  const Mesh mesh = shapes::grid(24, 24, 24.0, 24.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  cluster::Clustering c =
      three_clusters(cache, [](double x, double y) { return y < 18.0 - 0.5 * (x - 12.0); });
  ASSERT_EQ(check(mesh, c), "");
  EXPECT_LT(rectangularity(c, 2), 0.85);
  int passes = 0;
  for (; passes < 20; ++passes) {
    const auto moved = cluster::detail::move_junctions(
        ClusterState{cache, c.face_cluster, c.corner_uv, c.edge_seam, c.by_criteria}, 4.0);
    if (moved.junctions == 0) break;
    EXPECT_EQ(moved.junctions, 1U);
    EXPECT_GT(moved.faces, 0U);
    ASSERT_EQ(check(mesh, c), "") << "after pass " << passes;
  }
  EXPECT_GE(passes, 1);
  EXPECT_LT(passes, 20);
  for (Index k = 0; k < 3; ++k) EXPECT_GT(rectangularity(c, k), 0.97) << "cluster " << k;
  // On a flat grid the continued flattenings are the faces' own positions.
  std::size_t unmarked = 0;
  for (Face f : mesh.faces()) {
    const auto p = cache.points(f);
    for (int j = 0; j < 3; ++j)
      EXPECT_LT((c.corner_uv[f.idx()][j] - p[j].head<2>()).norm(), 1e-6) << "face " << f.idx();
    unmarked += c.by_criteria[f.idx()] == 0 ? 1 : 0;
  }
  EXPECT_GT(unmarked, 0U);
}

TEST(ClusterJunctions, RectanglesStayAsTheyAre) {
  // A T-junction of three rectangles: no move can raise their rectangularity.
  const Mesh mesh = shapes::grid(24, 24, 24.0, 24.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  cluster::Clustering c = three_clusters(cache, [](double, double y) { return y < 12.0; });
  const std::vector<Index> before = c.face_cluster;
  const auto moved = cluster::detail::move_junctions(
      ClusterState{cache, c.face_cluster, c.corner_uv, c.edge_seam, c.by_criteria}, 4.0);
  EXPECT_EQ(moved.junctions, 0U);
  EXPECT_EQ(c.face_cluster, before);
}

TEST(ClusterJunctions, SeamedClustersAreLeftAlone) {
  // The slanted junction again, with a seam inside cluster 2: its junctions do not move.
  const Mesh mesh = shapes::grid(24, 24, 24.0, 24.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  cluster::Clustering c =
      three_clusters(cache, [](double x, double y) { return y < 18.0 - 0.5 * (x - 12.0); });
  for (Edge e : mesh.edges()) {
    const Face f = mesh.face(mesh.halfedge(e, 0)), g = mesh.face(mesh.halfedge(e, 1));
    if (f.is_valid() && g.is_valid() && c.face_cluster[f.idx()] == 2 &&
        c.face_cluster[g.idx()] == 2) {
      c.edge_seam[e.idx()] = 1;
      break;
    }
  }
  const std::vector<Index> before = c.face_cluster;
  EXPECT_EQ(cluster::detail::move_junctions(
                ClusterState{cache, c.face_cluster, c.corner_uv, c.edge_seam, c.by_criteria}, 4.0)
                .junctions,
            0U);
  EXPECT_EQ(c.face_cluster, before);
}

double median_rectangularity(const cluster::Clustering& c) {
  std::vector<double> r;
  for (const auto& k : c.clusters) r.push_back(k.rectangularity);
  std::sort(r.begin(), r.end());
  return r[r.size() / 2];
}

TEST(ClusterJunctions, RaiseRectangularityOnSpot) {
  // Measured: 52 clusters either way; median rectangularity 0.720 without the moves, 0.748 with
  // one pass (29 junctions moved).
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj").mesh;
  cluster::ClusterOptions o;
  o.borders.merge_below = 0.0;  // the same clusters either way
  const cluster::Clustering moved = cluster::cluster(mesh, o);
  o.borders.junction_passes = 0;
  const cluster::Clustering still = cluster::cluster(mesh, o);
  EXPECT_EQ(cluster::check_clustering(mesh, moved), "");
  EXPECT_EQ(still.stats.junctions_moved, 0U);
  EXPECT_GT(moved.stats.junctions_moved, 20U);
  EXPECT_GT(moved.stats.faces_moved_at_junctions, moved.stats.junctions_moved);
  EXPECT_EQ(moved.clusters.size(), still.clusters.size());
  EXPECT_GT(median_rectangularity(moved), median_rectangularity(still) + 0.02);
}

TEST(ClusterJunctions, BadPassCountIsRejected) {
  cluster::ClusterOptions o;
  o.borders.junction_passes = -1;
  test::expect_usage_error([&] { (void)cluster::cluster(shapes::cube(2), o); },
                           "cluster options: junction_passes -1 must be >= 0");
}

}  // namespace
}  // namespace rectatlas
