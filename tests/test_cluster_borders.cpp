// What keeps Phase I's charts free of slits and their borders short: growth never pinches a
// cluster, short sharp runs are not creases, borders are replaced by shortest paths, and faces
// sticking out of a cluster are handed back (cluster/growth.h, cluster/straighten_borders.h,
// cluster/smooth_borders.h).

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cluster/cluster_state.h"
#include "cluster/growth.h"
#include "cluster/smooth_borders.h"
#include "cluster/straighten_borders.h"
#include "helpers.h"

namespace rectatlas {
namespace {

using cluster::detail::ClusterState;

// Runs of cluster c around v, cyclically: 1 for a cluster touching v along one fan; 2 or more
// when it touches itself there (a pinch).
int runs_around(const Mesh& mesh, const std::vector<Index>& face_cluster, Vertex v, Index c) {
  std::vector<bool> in;
  mesh.for_each_outgoing(v, [&](Halfedge h) {
    const Face f = mesh.face(h);
    in.push_back(f.is_valid() && face_cluster[f.idx()] == c);
  });
  int runs = 0;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i] && !in[(i + in.size() - 1) % in.size()]) ++runs;
  return runs;
}

TEST(ClusterPinch, GrowthNeverTouchesItself) {
  // One cluster with no size cap grows around the tube of a torus until its fronts meet on the
  // far side, where every face would close the ring: under the criteria it must stop short of
  // touching itself at a vertex rather than enclose a pocket it could fill only through a seam.
  const Mesh mesh = shapes::torus(48, 16);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  cluster::detail::GrowthOptions g;
  g.stretch_bound = 1e6;  // distortion would stop it before the fronts meet
  cluster::detail::Growth growth(cache, g);
  const Face seed(0);
  growth.plant(0, seed, cluster::detail::flatten_alone(cache.points(seed)),
               Eigen::Vector2d::Ones());
  growth.grow(false);
  std::size_t faces = 0, pinched = 0;
  for (Face f : mesh.faces()) faces += growth.face_cluster[f.idx()] == 0 ? 1 : 0;
  for (Vertex v : mesh.vertices()) pinched += runs_around(mesh, growth.face_cluster, v, 0) > 1;
  EXPECT_GT(faces, mesh.num_faces() / 2) << "the cluster should cover most of the torus";
  EXPECT_EQ(pinched, 0U);
  for (std::uint8_t s : growth.seam) EXPECT_EQ(s, 0);
}

TEST(ClusterCreases, ShortSharpRunsAreNotFeatures) {
  // A cube's twelve edges form one crease line 24 long: kept for any threshold below that,
  // dropped above.
  const Mesh cube = shapes::cube(4);
  const auto count = [](const cluster::detail::MeshCache& c) {
    std::size_t n = 0;
    for (std::uint8_t f : c.feature) n += f;
    return n;
  };
  EXPECT_EQ(count(cluster::detail::MeshCache(cube, 80.0, 0.0)), 12U * 4U);
  EXPECT_EQ(count(cluster::detail::MeshCache(cube, 80.0, 23.0)), 12U * 4U);
  EXPECT_EQ(count(cluster::detail::MeshCache(cube, 80.0, 25.0)), 0U);

  // A flat grid with one vertex pulled up into a sharp spike: edges around it are sharp, but
  // their line is under 4 long.
  Mesh grid = shapes::grid(10, 10);
  const Vertex tip(5 * 11 + 5);
  grid.position(tip).z() = 0.5;
  EXPECT_GT(count(cluster::detail::MeshCache(grid, 80.0, 0.0)), 0U);
  EXPECT_EQ(count(cluster::detail::MeshCache(grid, 80.0, 4.0)), 0U);
}

TEST(ClusterSmoothBorders, SpikeFaceGoesBack) {
  // An 8 × 8 grid split down the middle, plus one face of the right half given to the left: it
  // meets the right half along two edges, so it moves back, and the straight border stays.
  const Mesh mesh = shapes::grid(8, 8, 8.0, 8.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  std::vector<Index> face_cluster(mesh.num_faces());
  std::vector<cluster::detail::Uv3> uv(mesh.num_faces());
  for (Face f : mesh.faces()) {
    const auto p = cache.points(f);
    face_cluster[f.idx()] = (p[0] + p[1] + p[2]).x() / 3.0 < 4.0 ? 0 : 1;
    for (int k = 0; k < 3; ++k) uv[f.idx()][k] = p[k].head<2>();
  }
  // The right-half face with an edge on x = 4 and its apex inside the right half.
  Face spike;
  for (Face f : mesh.faces()) {
    const auto p = cache.points(f);
    int on_border = 0;
    for (const auto& x : p) on_border += x.x() == 4.0 ? 1 : 0;
    if (face_cluster[f.idx()] == 1 && on_border == 2 && (p[0] + p[1] + p[2]).y() / 3.0 > 3.0) {
      spike = f;
      break;
    }
  }
  ASSERT_TRUE(spike.is_valid());
  const std::vector<Index> straight = face_cluster;
  face_cluster[spike.idx()] = 0;
  const std::vector<std::uint8_t> seam(mesh.num_edges(), 0);
  std::vector<std::uint8_t> by_criteria(mesh.num_faces(), 1);
  EXPECT_EQ(
      cluster::detail::smooth_borders(ClusterState{cache, face_cluster, uv, seam, by_criteria}),
      1U);
  EXPECT_EQ(face_cluster, straight);
  EXPECT_EQ(by_criteria[spike.idx()], 0);
  // Already straight: nothing moves.
  EXPECT_EQ(
      cluster::detail::smooth_borders(ClusterState{cache, face_cluster, uv, seam, by_criteria}),
      0U);
}

// Total length of the edges between two clusters.
double border_length(const Mesh& mesh, const std::vector<Index>& face_cluster) {
  double length = 0.0;
  for (Edge e : mesh.edges()) {
    const Face f = mesh.face(mesh.halfedge(e, 0)), g = mesh.face(mesh.halfedge(e, 1));
    if (f.is_valid() && g.is_valid() && face_cluster[f.idx()] != face_cluster[g.idx()])
      length += mesh::edge_length(mesh, e);
  }
  return length;
}

// A 16 × 16 grid cut by a staircase from (6, 0) to (10, 16), x = 6 and 10 by turns every four
// rows: cluster 0 left of it, 1 right; flattenings where the faces are.
void staircase(const cluster::detail::MeshCache& cache, std::vector<Index>& face_cluster,
               std::vector<cluster::detail::Uv3>& uv) {
  face_cluster.resize(cache.mesh.num_faces());
  uv.resize(cache.mesh.num_faces());
  for (Face f : cache.mesh.faces()) {
    const auto p = cache.points(f);
    const Eigen::Vector3d centre = (p[0] + p[1] + p[2]) / 3.0;
    const double step = static_cast<int>(centre.y() / 4.0) % 2 == 0 ? 6.0 : 10.0;
    face_cluster[f.idx()] = centre.x() < step ? 0 : 1;
    for (int k = 0; k < 3; ++k) uv[f.idx()][k] = p[k].head<2>();
  }
}

TEST(ClusterStraightenBorders, StaircaseBecomesShortestPath) {
  // The staircase is 28 long. The shortest edge path between its ends through the two clusters
  // follows the grid's diagonals: 12 vertical edges and 4 diagonals, 12 + 4√2 = 17.66 (in one of
  // several orders). On a flat grid the conformal continuation of a flattening is the flattening:
  // the moved faces land where they are.
  const Mesh mesh = shapes::grid(16, 16, 16.0, 16.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  cluster::Clustering c;
  staircase(cache, c.face_cluster, c.corner_uv);
  EXPECT_NEAR(border_length(mesh, c.face_cluster), 28.0, 1e-9);
  c.edge_seam.assign(mesh.num_edges(), 0);
  c.by_criteria.assign(mesh.num_faces(), 1);
  const auto result = cluster::detail::straighten_borders(
      ClusterState{cache, c.face_cluster, c.corner_uv, c.edge_seam, c.by_criteria}, 4.0);
  EXPECT_EQ(result.borders, 1U);
  EXPECT_GT(result.faces, 0U);
  EXPECT_NEAR(border_length(mesh, c.face_cluster), 12.0 + 4.0 * std::sqrt(2.0), 1e-9);
  c.clusters.resize(2);
  std::size_t unmarked = 0;
  for (Face f : mesh.faces()) {
    const Index k = c.face_cluster[f.idx()];
    c.clusters[k].faces.push_back(f);
    unmarked += c.by_criteria[f.idx()] == 0 ? 1 : 0;
    const auto p = cache.points(f);
    for (int j = 0; j < 3; ++j)
      EXPECT_LT((c.corner_uv[f.idx()][j] - p[j].head<2>()).norm(), 1e-9) << "face " << f.idx();
  }
  EXPECT_GE(unmarked, result.faces);
  EXPECT_EQ(cluster::check_clustering(mesh, c), "");
  // Already a shortest path: nothing moves.
  const std::vector<Index> straight = c.face_cluster;
  EXPECT_EQ(cluster::detail::straighten_borders(
                ClusterState{cache, c.face_cluster, c.corner_uv, c.edge_seam, c.by_criteria}, 4.0)
                .borders,
            0U);
  EXPECT_EQ(c.face_cluster, straight);
}

TEST(ClusterStraightenBorders, SeamedClustersAreLeftAlone) {
  // The same staircase, but cluster 0 has a seam (an edge between two of its faces where its
  // flattening is cut): its border is not touched.
  const Mesh mesh = shapes::grid(16, 16, 16.0, 16.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  std::vector<Index> face_cluster;
  std::vector<cluster::detail::Uv3> uv;
  staircase(cache, face_cluster, uv);
  std::vector<std::uint8_t> seam(mesh.num_edges(), 0);
  for (Edge e : mesh.edges()) {
    const Face f = mesh.face(mesh.halfedge(e, 0)), g = mesh.face(mesh.halfedge(e, 1));
    if (f.is_valid() && g.is_valid() && face_cluster[f.idx()] == 0 && face_cluster[g.idx()] == 0) {
      seam[e.idx()] = 1;
      break;
    }
  }
  std::vector<std::uint8_t> by_criteria(mesh.num_faces(), 1);
  const std::vector<Index> before = face_cluster;
  EXPECT_EQ(cluster::detail::straighten_borders(
                ClusterState{cache, face_cluster, uv, seam, by_criteria}, 4.0)
                .borders,
            0U);
  EXPECT_EQ(face_cluster, before);
}

#if !RECTATLAS_TEST_ASAN
TEST(ClusterStraightenBorders, ShorterBordersOnGargoyle) {
  // Measured: 7056 before, 5407 after (0.77).
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/gargoyle.obj").mesh;
  // Junction moves lengthen the borders again (they trade length for rectangularity).
  cluster::ClusterOptions o;
  o.borders.junction_passes = 0;
  const cluster::Clustering straight = cluster::cluster(mesh, o);
  o.borders.straighten_borders = false;
  const cluster::Clustering grown = cluster::cluster(mesh, o);
  EXPECT_EQ(cluster::check_clustering(mesh, straight), "");
  EXPECT_GT(straight.stats.borders_straightened, 100U);
  const double before = border_length(mesh, grown.face_cluster);
  const double after = border_length(mesh, straight.face_cluster);
  EXPECT_LT(after, 0.85 * before) << before << " -> " << after;
}

class ClusterSeams : public ::testing::TestWithParam<const char*> {};

TEST_P(ClusterSeams, NoSeamsWithoutTheSeamFallback) {
  // Seams are slits Phase II opens onto rectangle sides. Before growth stopped pinching and
  // short sharp runs stopped being creases, gargoyle had seams on 2.2% of its edges and dragon
  // on 4.6%; then the final growth's last pass still cut up to 0.24% (dragon: 238 edges). The
  // faces it placed now become clusters of their own, so there are none; the paper's seam
  // fallback still cuts them.
  const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/" + GetParam();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const Mesh mesh = io::read_mesh(path).mesh;
  const auto seams = [](const cluster::Clustering& c) {
    std::size_t n = 0;
    for (std::uint8_t s : c.edge_seam) n += s;
    return n;
  };
  const cluster::Clustering c = cluster::cluster(mesh);
  EXPECT_EQ(seams(c), 0U);
  EXPECT_EQ(cluster::check_clustering(mesh, c), "");
  cluster::ClusterOptions fallback;
  fallback.seam_fallback = true;
  EXPECT_GT(seams(cluster::cluster(mesh, fallback)), 0U);
}

INSTANTIATE_TEST_SUITE_P(Shared, ClusterSeams,
                         ::testing::Values("gargoyle.obj", "dragon.obj", "horse.obj"),
                         [](const auto& info) {
                           std::string s = info.param;
                           return s.substr(0, s.find('.'));
                         });
#endif

}  // namespace
}  // namespace rectatlas
