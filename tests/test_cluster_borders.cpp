// What keeps Phase I's charts free of slits: growth never pinches a cluster, short sharp runs are
// not creases, and faces sticking out of a cluster are handed back (cluster/growth.h,
// cluster/smooth_borders.h).

#include <rectatlas/cluster.h>
#include <rectatlas/io.h>
#include <rectatlas/shapes.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cluster/growth.h"
#include "cluster/smooth_borders.h"
#include "helpers.h"

namespace rectatlas {
namespace {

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
  EXPECT_EQ(cluster::detail::smooth_borders(cache, face_cluster, uv, seam, by_criteria), 1U);
  EXPECT_EQ(face_cluster, straight);
  EXPECT_EQ(by_criteria[spike.idx()], 0);
  // Already straight: nothing moves.
  EXPECT_EQ(cluster::detail::smooth_borders(cache, face_cluster, uv, seam, by_criteria), 0U);
}

#if !RECTATLAS_TEST_ASAN
class ClusterSeams : public ::testing::TestWithParam<const char*> {};

TEST_P(ClusterSeams, FewSeams) {
  // Seams are slits Phase II opens onto rectangle sides. Before growth stopped pinching and
  // short sharp runs stopped being creases, gargoyle had seams on 2.2% of its edges and dragon
  // on 4.6%; now at most 0.13% (dragon).
  const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/" + GetParam();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const Mesh mesh = io::read_mesh(path).mesh;
  const cluster::Clustering c = cluster::cluster(mesh);
  std::size_t seams = 0;
  for (std::uint8_t s : c.edge_seam) seams += s;
  EXPECT_LT(static_cast<double>(seams), 0.0025 * static_cast<double>(mesh.num_edges()));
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
