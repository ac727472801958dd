// Phase I clustering (paper §4): cluster::cluster(), cluster::distortion() and
// cluster::check_clustering() on small and odd meshes, the built-in shapes and the shared meshes.
//
// Set RECTATLAS_TEST_VERBOSE=1 to print the measured values the thresholds below were chosen from.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "cluster/growth.h"
#include "cluster/territories.h"
#include "helpers.h"

namespace rectatlas {
namespace {

using cluster::Clustering;
using cluster::ClusterOptions;

bool verbose() {
  const char* v = std::getenv("RECTATLAS_TEST_VERBOSE");
  return v != nullptr && *v != '\0' && std::strcmp(v, "0") != 0;
}

template <class... Args>
void note(const char* format, Args... args) {
  if (!verbose()) return;
  std::printf("[ measure  ] ");
  std::printf(format, args...);
  std::printf("\n");
  std::fflush(stdout);
}

std::array<Eigen::Vector3d, 3> points(const Mesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  return {mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2])};
}

//! Long side over short side of a cluster's bounding rectangle in its frame.
double extent_ratio(const cluster::Cluster& k) {
  const double lo = std::min(k.extent.x(), k.extent.y());
  const double hi = std::max(k.extent.x(), k.extent.y());
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

//! Everything cluster() promises for any mesh, checked independently of check_clustering()
//! where that is cheap: the cluster lists, the areas, the stretch bound of criteria faces.
void expect_valid(const Mesh& mesh, const Clustering& c, const ClusterOptions& options) {
  EXPECT_EQ(cluster::check_clustering(mesh, c), "");
  const std::size_t nf = mesh.num_faces();
  ASSERT_EQ(c.face_cluster.size(), nf);
  ASSERT_EQ(c.corner_uv.size(), nf);
  ASSERT_EQ(c.by_criteria.size(), nf);
  ASSERT_EQ(c.edge_seam.size(), mesh.num_edges());
  ASSERT_FALSE(c.clusters.empty());

  // Each face is listed exactly once, by the cluster face_cluster names.
  std::vector<int> listed(nf, 0);
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    EXPECT_FALSE(c.clusters[k].faces.empty()) << "cluster " << k << " is empty";
    for (Face f : c.clusters[k].faces) {
      ASSERT_LT(f.idx(), nf);
      ++listed[f.idx()];
      EXPECT_EQ(c.face_cluster[f.idx()], k) << "face " << f.idx() << " listed by cluster " << k;
    }
  }
  for (std::size_t f = 0; f < nf; ++f) {
    EXPECT_EQ(listed[f], 1) << "face " << f << " is listed " << listed[f] << " times";
    if (listed[f] != 1) break;
  }

  // Cluster areas: each the sum of its faces, all together the surface.
  const double total = mesh::total_area(mesh);
  double sum = 0.0;
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    double own = 0.0;
    for (Face f : c.clusters[k].faces) own += mesh::face_area(mesh, f);
    EXPECT_NEAR(c.clusters[k].area, own, 1e-9 * std::max(1.0, own)) << "cluster " << k;
    sum += c.clusters[k].area;
    EXPECT_GT(c.clusters[k].rectangularity, 0.0) << "cluster " << k;
    EXPECT_LE(c.clusters[k].rectangularity, 1.0) << "cluster " << k;
  }
  EXPECT_NEAR(sum, total, 1e-9 * total);

  // Faces admitted under the criteria (§4.3) respect the distortion bound; every face's
  // distortion is finite (no flipped or degenerate flattening) and at most its cluster's maximum.
  std::size_t over = 0;
  for (Face f : mesh.faces()) {
    const double d = cluster::distortion(points(mesh, f), c.corner_uv[f.idx()]);
    EXPECT_TRUE(std::isfinite(d)) << "face " << f.idx();
    const cluster::Cluster& k = c.clusters[c.face_cluster[f.idx()]];
    EXPECT_LE(d, k.max_distortion + 1e-9) << "face " << f.idx();
    if (c.by_criteria[f.idx()] == 1 && !(d <= options.criteria.stretch_bound + 1e-9)) {
      if (over++ < 5)
        ADD_FAILURE() << "face " << f.idx() << " was admitted by the criteria with distortion " << d
                      << " > " << options.criteria.stretch_bound;
    }
  }
  EXPECT_EQ(over, 0U);
}

double median_rectangularity(const Clustering& c) {
  std::vector<double> r;
  for (const auto& k : c.clusters) r.push_back(k.rectangularity);
  std::sort(r.begin(), r.end());
  return r.empty() ? 0.0 : r[r.size() / 2];
}

void note_result(const char* name, const Mesh& mesh, const Clustering& c) {
  std::size_t criteria = 0;
  for (auto b : c.by_criteria) criteria += b;
  note(
      "%s: %zu faces, %zu clusters, %d iterations, unassigned before final %.4f, %zu final-growth "
      "faces, %zu by criteria, median rectangularity %.3f, %.2f s",
      name, mesh.num_faces(), c.clusters.size(), c.stats.iterations,
      c.stats.unassigned_fraction_before_final, c.stats.faces_in_final_growth, criteria,
      median_rectangularity(c), c.stats.seconds_total);
}

Clustering cluster_and_check(const char* name, const Mesh& mesh,
                             const ClusterOptions& options = {}) {
  Clustering c = cluster::cluster(mesh, options);
  note_result(name, mesh, c);
  expect_valid(mesh, c, options);
  return c;
}

// -- distortion() known answers ----------------------------------------------------------------

const std::array<Eigen::Vector3d, 3> kRightTriangle = {
    Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};

std::array<Eigen::Vector2d, 3> scaled_flat(double s) {
  return {Eigen::Vector2d(0, 0), Eigen::Vector2d(s, 0), Eigen::Vector2d(0, s)};
}

TEST(ClusterDistortion, IdentityIsOne) {
  EXPECT_NEAR(cluster::distortion(kRightTriangle, scaled_flat(1.0)), 1.0, 1e-12);
}

TEST(ClusterDistortion, RigidMotionIsOne) {
  // The same triangle tilted in 3D and rotated and translated in the plane.
  const Eigen::Vector3d a(1, 2, 3), x = Eigen::Vector3d(1, 1, 0).normalized(),
                                    y = Eigen::Vector3d(0, 0, 1);
  const std::array<Eigen::Vector3d, 3> p = {a, a + x, a + y};
  const double c = std::cos(0.7), s = std::sin(0.7);
  const Eigen::Vector2d t(-4, 5);
  const std::array<Eigen::Vector2d, 3> u = {t, t + Eigen::Vector2d(c, s),
                                            t + Eigen::Vector2d(-s, c)};
  EXPECT_NEAR(cluster::distortion(p, u), 1.0, 1e-12);
}

TEST(ClusterDistortion, StretchAndShrinkArePenalized) {
  EXPECT_NEAR(cluster::distortion(kRightTriangle, scaled_flat(2.0)), 2.0, 1e-12);
  EXPECT_NEAR(cluster::distortion(kRightTriangle, scaled_flat(0.5)), 2.0, 1e-12);
  // Anisotropic: stretched 3× along u, unchanged along v: Γ = 3.
  const std::array<Eigen::Vector2d, 3> u = {Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 0),
                                            Eigen::Vector2d(0, 1)};
  EXPECT_NEAR(cluster::distortion(kRightTriangle, u), 3.0, 1e-12);
  // Squashed to a quarter along v: 1/γ = 4.
  const std::array<Eigen::Vector2d, 3> w = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0),
                                            Eigen::Vector2d(0, 0.25)};
  EXPECT_NEAR(cluster::distortion(kRightTriangle, w), 4.0, 1e-12);
}

TEST(ClusterDistortion, FlippedOrDegenerateIsInfinite) {
  const std::array<Eigen::Vector2d, 3> flipped = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 1),
                                                  Eigen::Vector2d(1, 0)};
  EXPECT_EQ(cluster::distortion(kRightTriangle, flipped), std::numeric_limits<double>::infinity());
  const std::array<Eigen::Vector2d, 3> collapsed = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0),
                                                    Eigen::Vector2d(2, 0)};
  EXPECT_EQ(cluster::distortion(kRightTriangle, collapsed),
            std::numeric_limits<double>::infinity());
}

// -- options validation ------------------------------------------------------------------------

TEST(ClusterOptions, InvalidOptionsThrowUsageError) {
  const Mesh mesh = shapes::tetrahedron();
  {
    ClusterOptions o;
    o.criteria.stretch_bound = 0.5;
    EXPECT_THROW(cluster::cluster(mesh, o), UsageError);
  }
  {
    ClusterOptions o;
    o.criteria.feature_angle = 0.0;
    EXPECT_THROW(cluster::cluster(mesh, o), UsageError);
  }
  {
    ClusterOptions o;
    o.kmeans.max_iterations = 0;
    EXPECT_THROW(cluster::cluster(mesh, o), UsageError);
  }
  {
    ClusterOptions o;
    o.criteria.stretch_bound = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(cluster::cluster(mesh, o), UsageError);
  }
  {
    ClusterOptions o;
    o.threads = -1;
    EXPECT_THROW(cluster::cluster(mesh, o), UsageError);
  }
  // The boundary values are accepted.
  ClusterOptions ok;
  ok.criteria.stretch_bound = 1.0;
  ok.criteria.feature_angle = 180.0;
  ok.kmeans.max_iterations = 1;
  ok.kmeans.settle_iterations = 0;
  EXPECT_NO_THROW(cluster::cluster(mesh, ok));
}

// -- small and odd meshes ----------------------------------------------------------------------

TEST(ClusterSmall, Tetrahedron) {
  const Mesh mesh = shapes::tetrahedron();
  const Clustering c = cluster_and_check("tetrahedron", mesh);
  // Every dihedral angle of a regular tetrahedron (≈ 109.5° between normals) is a feature at
  // the default 60°: no cluster can cross an edge, so each face is its own cluster.
  EXPECT_EQ(c.clusters.size(), 4U);
}

TEST(ClusterSmall, SingleTriangle) {
  const Mesh mesh = shapes::single_triangle();
  const Clustering c = cluster_and_check("single triangle", mesh);
  ASSERT_EQ(c.clusters.size(), 1U);
  EXPECT_EQ(c.by_criteria[0], 1);
  EXPECT_NEAR(cluster::distortion(points(mesh, Face(0)), c.corner_uv[0]), 1.0, 1e-9);
  EXPECT_NEAR(c.clusters[0].area, 0.5, 1e-12);
}

TEST(ClusterSmall, EmptyMeshGivesEmptyClustering) {
  const Clustering c = cluster::cluster(Mesh());
  EXPECT_TRUE(c.clusters.empty());
  EXPECT_TRUE(c.face_cluster.empty());
}

TEST(ClusterSmall, FlatGridIsOneRectangle) {
  // max_chart_radius = 0 (the default, set explicitly so that a change of default does not
  // silently change this test): no size cap, so only distortion bounds a chart, and a flat
  // grid flattens isometrically: the whole grid is one cluster, its flattening the rectangle.
  const Mesh mesh = shapes::grid(30, 20, 3.0, 2.0);
  ClusterOptions o;
  o.max_chart_radius = 0.0;
  const Clustering c = cluster_and_check("grid 30x20", mesh, o);
  ASSERT_EQ(c.clusters.size(), 1U);
  const cluster::Cluster& k = c.clusters[0];
  note("grid 30x20: rectangularity %.6f, extent %.6f x %.6f", k.rectangularity, k.extent.x(),
       k.extent.y());
  EXPECT_GT(k.rectangularity, 0.99);
  const double lo = std::min(k.extent.x(), k.extent.y());
  const double hi = std::max(k.extent.x(), k.extent.y());
  EXPECT_NEAR(hi, 3.0, 0.02 * 3.0);
  EXPECT_NEAR(lo, 2.0, 0.02 * 2.0);
  for (Face f : mesh.faces()) {
    EXPECT_NEAR(cluster::distortion(points(mesh, f), c.corner_uv[f.idx()]), 1.0, 1e-6);
    EXPECT_EQ(c.by_criteria[f.idx()], 1);
  }
  for (auto s : c.edge_seam) EXPECT_EQ(s, 0);
}

TEST(ClusterSmall, OneQuadWideStripIsSeededAlongItsLength) {
  // Every face of a strip one quad wide touches the mesh boundary, so the front from the
  // features reaches all of them at once. Farthest-point sampling used to stop there at one seed
  // per call: 13 clusters, 93% of the area unassigned before the final growth, which has no size
  // cap and made one cluster 18.7 of the strip's 20 units long (a 20 × 37326 texel chart).
  const Mesh mesh = shapes::grid(2000, 1, 20.0, 0.01);
  const Clustering c = cluster_and_check("strip 2000x1", mesh, {});
  EXPECT_LT(c.stats.unassigned_fraction_before_final, 0.02);
  EXPECT_GT(c.clusters.size(), 50U);
  double longest = 0.0;
  for (const cluster::Cluster& k : c.clusters) longest = std::max(longest, k.extent.maxCoeff());
  EXPECT_LT(longest, 1.0);
}

//! Every cluster lies on one side of the cube: all its faces have the same normal.
void expect_clusters_on_one_side(const Mesh& mesh, const Clustering& c) {
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const Eigen::Vector3d n0 = mesh::face_normal(mesh, c.clusters[k].faces.front());
    for (Face f : c.clusters[k].faces)
      EXPECT_GT(mesh::face_normal(mesh, f).dot(n0), 1.0 - 1e-9)
          << "cluster " << k << " face " << f.idx();
  }
}

TEST(ClusterSmall, CubeGivesOneClusterPerSide) {
  // Without a size cap every side of the cube (flat, bounded by 90° creases that growth never
  // crosses) is one cluster. The default cap (max_chart_radius = 0.09 of sqrt(area) = 0.44 here)
  // is smaller than a side's half-width 1, so the default splits each side: see the next test.
  const Mesh mesh = shapes::cube(8);
  ClusterOptions o;
  o.max_chart_radius = 0.0;
  const Clustering c = cluster_and_check("cube 8, no cap", mesh, o);
  ASSERT_EQ(c.clusters.size(), 6U);
  expect_clusters_on_one_side(mesh, c);
  std::vector<Eigen::Vector3d> side_normals;
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const cluster::Cluster& cl = c.clusters[k];
    EXPECT_EQ(cl.faces.size(), 2U * 8U * 8U) << "cluster " << k;
    const Eigen::Vector3d n0 = mesh::face_normal(mesh, cl.faces.front());
    for (const Eigen::Vector3d& n : side_normals) EXPECT_LT(n.dot(n0), 0.5) << "cluster " << k;
    side_normals.push_back(n0);
    note("cube cluster %zu: rectangularity %.6f, extent %.4f x %.4f", k, cl.rectangularity,
         cl.extent.x(), cl.extent.y());
    EXPECT_GT(cl.rectangularity, 0.99) << "cluster " << k;
    EXPECT_NEAR(std::max(cl.extent.x(), cl.extent.y()), 2.0, 0.02 * 2.0) << "cluster " << k;
    EXPECT_NEAR(std::min(cl.extent.x(), cl.extent.y()), 2.0, 0.02 * 2.0) << "cluster " << k;
  }
}

TEST(ClusterSmall, CubeWithDefaultsNeverCrossesACrease) {
  const Mesh mesh = shapes::cube(8);
  const ClusterOptions o;
  const Clustering c = cluster_and_check("cube 8, defaults", mesh, o);
  EXPECT_GE(c.clusters.size(), 6U);
  expect_clusters_on_one_side(mesh, c);
  if (o.max_chart_radius == 0.0 || o.max_chart_radius * std::sqrt(24.0) >= 1.5) {
    // A cap that lets a cluster reach across a whole side: one cluster per side.
    EXPECT_EQ(c.clusters.size(), 6U);
  }
}

TEST(ClusterSmall, Cylinder) {
  const Mesh mesh = shapes::cylinder(32, 16, 1.0, 2.0);
  cluster_and_check("cylinder 32x16", mesh);
}

TEST(ClusterSmall, Sphere) {
  const Mesh mesh = shapes::sphere(32, 16);
  cluster_and_check("sphere 32x16", mesh);
}

TEST(ClusterSmall, TorusGenusOne) {
  const Mesh mesh = shapes::torus(48, 16);
  ASSERT_EQ(mesh::topology(mesh).genus, 1);
  const Clustering c = cluster_and_check("torus 48x16", mesh);
  // A genus-1 surface is no disk: it needs at least two clusters, or seams.
  std::size_t seams = 0;
  for (auto s : c.edge_seam) seams += s;
  EXPECT_TRUE(c.clusters.size() > 1 || seams > 0);
}

TEST(ClusterSmall, TwoDisjointComponents) {
  // Two unit squares far apart, as a soup repaired into one Mesh with two components.
  const PolygonSoup soup = test::make_soup(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {6, 1, 0}, {5, 1, 0}},
      {{0, 1, 2, 3}, {4, 5, 6, 7}});
  const Mesh mesh = mesh::repair(soup).mesh;
  ASSERT_EQ(mesh.num_faces(), 4U);
  ASSERT_EQ(mesh::connected_components(mesh).count, 2U);
  const auto on_left = [&](Face f) { return mesh.position(mesh.vertices(f)[0]).x() < 3.0; };
  // Defaults: the cap (0.09 sqrt(2) = 0.13) is smaller than the distance between the two
  // triangles' centroids of a square, so a square may be two clusters; none spans both squares.
  {
    const Clustering c = cluster_and_check("two squares, defaults", mesh);
    EXPECT_GE(c.clusters.size(), 2U);
    for (const auto& k : c.clusters)
      for (Face f : k.faces) EXPECT_EQ(on_left(f), on_left(k.faces.front()));
  }
  // No cap: each square is one cluster, flattened as the square it is.
  ClusterOptions o;
  o.max_chart_radius = 0.0;
  const Clustering c = cluster_and_check("two squares, no cap", mesh, o);
  ASSERT_EQ(c.clusters.size(), 2U);
  for (const auto& k : c.clusters) {
    ASSERT_EQ(k.faces.size(), 2U);
    EXPECT_EQ(on_left(k.faces[0]), on_left(k.faces[1]));
    EXPECT_GT(k.rectangularity, 0.99);
    EXPECT_NEAR(k.area, 1.0, 1e-12);
  }
}

TEST(ClusterSmall, GridAndSphereComponents) {
  // Components of different kinds and sizes in one mesh: a grid and a sphere.
  const Mesh a = shapes::grid(20, 20, 2.0, 2.0);
  const Mesh b = shapes::sphere(24, 12, 0.5);
  std::vector<Eigen::Vector3d> pos;
  std::vector<std::array<Index, 3>> tris;
  for (const Mesh* m : {&a, &b}) {
    const auto base = static_cast<Index>(pos.size());
    const Eigen::Vector3d shift = m == &a ? Eigen::Vector3d::Zero() : Eigen::Vector3d(10, 0, 0);
    for (Vertex v : m->vertices()) pos.push_back(m->position(v) + shift);
    for (Face f : m->faces()) {
      const auto v = m->vertices(f);
      tris.push_back({base + v[0].idx(), base + v[1].idx(), base + v[2].idx()});
    }
  }
  const Mesh mesh = Mesh::from_triangles(pos, tris);
  const Clustering c = cluster_and_check("grid + sphere", mesh);
  for (const auto& k : c.clusters) {
    const bool grid_side = k.faces.front().idx() < a.num_faces();
    for (Face f : k.faces) EXPECT_EQ(f.idx() < a.num_faces(), grid_side);
  }
}

TEST(ClusterShapes, Terrain) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kTerrain, 5000);
  cluster_and_check("terrain 5K", mesh);
}

TEST(ClusterShapes, Torus) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kTorus, 5000);
  cluster_and_check("bumpy torus 5K", mesh);
}

TEST(ClusterShapes, Creature) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 20000);
  const Clustering c = cluster_and_check("creature 20K", mesh);
  EXPECT_LT(c.stats.unassigned_fraction_before_final, 0.05);
}

TEST(ClusterShapes, SplitGrowthAgreesWithOneGrowth) {
  // The split growth freezes the border between its two halves for an iteration; it must still
  // give valid clusters (the criteria's stretch bound included), about as many as one growth,
  // with about as much left for the final growth.
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 30000);
  ASSERT_GE(mesh.num_faces(), 20000U);
  ClusterOptions o;
  o.kmeans.split_growth = false;
  const Clustering whole = cluster_and_check("creature 30K, one growth", mesh, o);
  o.kmeans.split_growth = true;
  const Clustering split = cluster_and_check("creature 30K, split growth", mesh, o);
  ASSERT_GE(whole.clusters.size(), 32U);
  EXPECT_NE(whole.face_cluster, split.face_cluster);
  EXPECT_LT(std::abs(static_cast<double>(split.clusters.size()) - whole.clusters.size()),
            0.3 * whole.clusters.size());
  EXPECT_LT(split.stats.unassigned_fraction_before_final,
            1.5 * whole.stats.unassigned_fraction_before_final + 0.005);
}

TEST(ClusterShapes, LooserRetryLeavesLessToTheFinalGrowth) {
  // The retry before the final growth tests boundary smoothness at retry_smoothness_angle: at
  // 30° (the default) it places faces that the 80° of the iterations would leave to the final
  // growth, which tests nothing; every cluster stays valid (the stretch bound included).
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj").mesh;
  ClusterOptions o;
  o.criteria.retry_smoothness_angle = o.criteria.smoothness_angle;
  const Clustering strict = cluster_and_check("spot, retry at 80°", mesh, o);
  o.criteria.retry_smoothness_angle = 30.0;
  const Clustering loose = cluster_and_check("spot, retry at 30°", mesh, o);
  EXPECT_LT(loose.stats.faces_in_final_growth, strict.stats.faces_in_final_growth);
  EXPECT_LT(loose.stats.unassigned_fraction_before_final,
            0.5 * strict.stats.unassigned_fraction_before_final);
  o.criteria.retry_smoothness_angle = 181.0;
  try {
    cluster::cluster(mesh, o);
    ADD_FAILURE() << "retry_smoothness_angle 181 was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("retry_smoothness_angle 181"), std::string::npos)
        << e.what();
  }
}

TEST(ClusterTerritories, SplitAtTheMedianAndNearestBySteps) {
  // A 1 × 1 grid in four vertical strips of clusters 0–3, with the faces of 0.45 < x < 0.55
  // left unassigned: split along x, clusters 0 and 1 form one group, 2 and 3 the other; every
  // face of the gap goes to the side it is nearer.
  const Mesh mesh = shapes::grid(40, 10, 1.0, 1.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  std::vector<Index> face_cluster(mesh.num_faces(), kInvalidIndex);
  std::vector<Face> centres(4);
  std::vector<double> best(4, 1e9);
  for (Face f : mesh.faces()) {
    const Eigen::Vector3d& c = cache.centroid[f.idx()];
    if (c.x() > 0.45 && c.x() < 0.55) continue;
    const auto k = static_cast<Index>(std::min(3.0, std::floor(4.0 * c.x())));
    face_cluster[f.idx()] = k;
    const double d = std::abs(c.x() - (k + 0.5) / 4.0) + std::abs(c.y() - 0.5);
    if (d < best[k]) {
      best[k] = d;
      centres[k] = f;
    }
  }
  const cluster::detail::Territories t =
      cluster::detail::split_territories(cache, face_cluster, centres, 0);
  ASSERT_EQ(t.cluster_group, (std::vector<std::uint8_t>{0, 0, 1, 1}));
  ASSERT_EQ(t.face_group.size(), mesh.num_faces());
  std::size_t gap = 0;
  for (Face f : mesh.faces()) {
    const double x = cache.centroid[f.idx()].x();
    const Index k = face_cluster[f.idx()];
    if (k != kInvalidIndex) {
      EXPECT_EQ(t.face_group[f.idx()], t.cluster_group[k]) << "face " << f.idx();
      continue;
    }
    ++gap;
    if (std::abs(x - 0.5) > 0.02) {
      EXPECT_EQ(t.face_group[f.idx()], x < 0.5 ? 0 : 1) << "x " << x;
    }
  }
  EXPECT_GT(gap, 0U);
  // Along y every centre has the same coordinate: the groups still split the faces about evenly.
  const cluster::detail::Territories ty =
      cluster::detail::split_territories(cache, face_cluster, centres, 1);
  const auto zeros = std::count(ty.face_group.begin(), ty.face_group.end(), 0);
  EXPECT_GT(zeros, static_cast<long>(mesh.num_faces() / 4));
  EXPECT_LT(zeros, static_cast<long>(3 * mesh.num_faces() / 4));
}

TEST(ClusterShapes, StretchBoundIsHonoured) {
  // A tighter bound than the default still holds for every face admitted by the criteria.
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 5000);
  ClusterOptions o;
  o.criteria.stretch_bound = 1.25;
  const Clustering tight = cluster_and_check("creature 5K, stretch 1.25", mesh, o);
  const Clustering loose = cluster_and_check("creature 5K, stretch 2", mesh);
  // A tighter bound cannot give fewer charts.
  EXPECT_GE(tight.clusters.size(), loose.clusters.size());
}

TEST(ClusterShapes, PaperSeamFallbackKeepsDisks) {
  // With the paper's case-1 fallback clusters may cut seams into themselves; each must still be
  // a disk once cut, and it must cut more seams than without it on a shape where fronts meet.
  const Mesh mesh = shapes::make_shape(shapes::Shape::kTorus, 5000);
  ClusterOptions o;
  o.seam_fallback = true;
  o.max_chart_radius = 0.3;
  const Clustering with = cluster_and_check("torus 5K, seam fallback", mesh, o);
  o.seam_fallback = false;
  const Clustering without = cluster_and_check("torus 5K, no seam fallback", mesh, o);
  const auto seams = [](const Clustering& c) {
    std::size_t n = 0;
    for (std::uint8_t s : c.edge_seam) n += s;
    return n;
  };
  EXPECT_GT(seams(with), seams(without));
}

TEST(ClusterShapes, Deterministic) {
  // Twice, on one thread and on all: the split growth (20K faces, 32 clusters or more) runs its
  // two halves side by side only with two threads or more.
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 30000);
  ASSERT_GE(mesh.num_faces(), 20000U);
  ClusterOptions one;
  one.threads = 1;
  const Clustering a = cluster::cluster(mesh, one);
  const Clustering b = cluster::cluster(mesh);
  ASSERT_GE(a.clusters.size(), 32U);
  ASSERT_EQ(a.face_cluster, b.face_cluster);
  ASSERT_EQ(a.edge_seam, b.edge_seam);
  ASSERT_EQ(a.by_criteria, b.by_criteria);
  ASSERT_EQ(a.corner_uv.size(), b.corner_uv.size());
  for (std::size_t f = 0; f < a.corner_uv.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      // Bit-exact: compare the representations, not within a tolerance.
      ASSERT_EQ(std::memcmp(a.corner_uv[f][k].data(), b.corner_uv[f][k].data(), 2 * sizeof(double)),
                0)
          << "face " << f << " corner " << k;
    }
  ASSERT_EQ(a.clusters.size(), b.clusters.size());
  for (std::size_t k = 0; k < a.clusters.size(); ++k) {
    EXPECT_EQ(a.clusters[k].frame.centre_face, b.clusters[k].frame.centre_face);
    EXPECT_EQ(a.clusters[k].rectangularity, b.clusters[k].rectangularity);
  }
}

// -- the shape of clusters ---------------------------------------------------------------------

//! Bounding box of the faces of cluster k admitted by the criteria, in the cluster's frame.
Eigen::Vector2d criteria_extent(const Clustering& c, std::size_t k) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (Face f : c.clusters[k].faces)
    if (c.by_criteria[f.idx()] == 1)
      for (const auto& x : c.corner_uv[f.idx()]) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
      }
  return hi - lo;
}

TEST(ClusterShape, IsolatedClusterIsSquare) {
  // Paper Fig. 2, literally: "an isolated cluster grown under the chessboard metric forms a
  // square in the parameterization domain". cluster() cannot grow one isolated cluster under a
  // cap well inside a mesh (it seeds about area / (2.4 R²) clusters at once, which compete: see
  // the next test), so this drives the growth of §4.2-§4.3 (cluster/growth.h) directly: one
  // cluster planted at the centre of a flat 120 × 120 grid, square aspect, cap R.
  const std::size_t n = 120;
  const double h = 1.0 / static_cast<double>(n);  // grid cell size
  const Mesh mesh = shapes::grid(n, n, 1.0, 1.0);
  const cluster::detail::MeshCache cache(mesh, 60.0, 0.0);
  const Face centre(static_cast<Index>(2 * (n * (n / 2) + n / 2)));
  for (const double radius : {0.1, 0.2, 0.3}) {
    for (const bool rigid : {false, true}) {
      cluster::detail::GrowthOptions g;
      g.max_radius = radius;
      cluster::detail::Growth growth(cache, g);
      // The frame: the grid's own axes, or the seed face's first edge along +u (as cluster()
      // plants seeds); on this grid both are axis-aligned or at 45°.
      const auto p = points(mesh, centre);
      cluster::detail::Uv3 uv;
      const Eigen::Vector3d m = (p[0] + p[1] + p[2]) / 3.0;
      for (int k = 0; k < 3; ++k) uv[k] = (p[k] - m).head<2>();
      if (rigid) uv = cluster::detail::flatten_alone(p);
      growth.plant(0, centre, uv, Eigen::Vector2d::Ones());
      growth.grow(false);

      Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector2d hi = -lo;
      double area = 0.0, uv_area = 0.0, worst = 1.0;
      std::size_t faces = 0;
      for (Face f : mesh.faces()) {
        if (growth.face_cluster[f.idx()] != 0) continue;
        ++faces;
        const auto& u = growth.uv[f.idx()];
        for (const auto& x : u) {
          lo = lo.cwiseMin(x);
          hi = hi.cwiseMax(x);
        }
        area += mesh::face_area(mesh, f);
        uv_area +=
            0.5 * ((u[1] - u[0]).x() * (u[2] - u[0]).y() - (u[1] - u[0]).y() * (u[2] - u[0]).x());
        worst = std::max(worst, cluster::distortion(points(mesh, f), u));
      }
      const Eigen::Vector2d e = hi - lo;
      const double rect = uv_area / (e.x() * e.y());
      note("isolated cluster, R %.2f, %s frame: %zu faces, extent %.4f x %.4f, rectangularity %.4f",
           radius, rigid ? "seed-edge" : "grid", faces, e.x(), e.y(), rect);
      // Measured: extent 2R + h on both axes (the cap applies to face centroids), rectangularity
      // 0.997 (R 0.1) to 0.9998 (R 0.3): the flat grid flattens isometrically.
      EXPECT_NEAR(e.x() / e.y(), 1.0, 0.02) << "R " << radius;
      EXPECT_GT(rect, 0.99) << "R " << radius;
      EXPECT_NEAR(area, uv_area, 1e-9) << "R " << radius;
      EXPECT_LT(worst, 1.0 + 1e-6) << "R " << radius;
      for (int axis = 0; axis < 2; ++axis) {
        EXPECT_GE(e[axis], 2.0 * radius - 1e-9) << "R " << radius;
        EXPECT_LE(e[axis], 2.0 * radius + 2.0 * h) << "R " << radius;
      }
    }
  }
}

TEST(ClusterShape, ChessboardDriverGivesSquarishClusters) {
  // The same through cluster(), one k-means step (max_iterations 1, settle 0). With a cap of
  // R = 0.2 on the unit square the driver seeds floor(1 / (0.6 · 4 R²)) = 10 clusters at once by
  // farthest-point sampling from the border (Driver::run), plus gap seeds: they compete, so no
  // cluster is isolated and Fig. 2 does not apply literally. Measured: 11 clusters; the one at
  // the centre is squeezed by its neighbours (0.37 × 0.27, rectangularity 0.80); the largest is
  // square (0.375 × 0.383, ratio 1.02) but not a full rectangle (rectangularity 0.79 - 0.82:
  // neighbours bite its corners). So: the largest cluster is square within 10%, reaches the cap,
  // is at least 0.7 rectangular, and no cluster's criteria faces extend beyond the cap.
  const std::size_t n = 120;
  const double h = 1.0 / static_cast<double>(n);
  const Mesh mesh = shapes::grid(n, n, 1.0, 1.0);
  ClusterOptions o;
  o.max_chart_radius = 0.2;  // sqrt(area) = 1: R = 0.2
  o.kmeans.max_iterations = 1;
  o.kmeans.settle_iterations = 0;
  // The shape the growth gives, before shortest paths replace its borders and junctions move.
  o.borders.straighten_borders = false;
  o.borders.junction_passes = 0;
  const Clustering c = cluster_and_check("grid 120x120, radius 0.2", mesh, o);
  ASSERT_GE(c.clusters.size(), 2U);
  std::size_t largest = 0;
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const auto& cl = c.clusters[k];
    const Eigen::Vector2d e = criteria_extent(c, k);
    note(
        "chessboard: cluster %zu: %zu faces, area %.4f, extent %.4f x %.4f, ratio %.3f, "
        "rectangularity %.3f, theta %.3f, criteria extent %.4f x %.4f",
        k, cl.faces.size(), cl.area, cl.extent.x(), cl.extent.y(), extent_ratio(cl),
        cl.rectangularity, cl.frame.theta, e.x(), e.y());
    if (cl.area > c.clusters[largest].area) largest = k;
    // The cap is a chessboard radius: a box of side 2R (+ a cell: it bounds centroids), in
    // whatever frame; the final re-orientation can turn it, to at most its diagonal.
    EXPECT_LE(std::max(e.x(), e.y()), std::sqrt(2.0) * (2.0 * o.max_chart_radius + 2.0 * h))
        << "cluster " << k;
  }
  const auto& cl = c.clusters[largest];
  EXPECT_NEAR(extent_ratio(cl), 1.0, 0.1);
  EXPECT_GT(cl.rectangularity, 0.7);
  EXPECT_GT(std::min(cl.extent.x(), cl.extent.y()), 0.8 * 2.0 * o.max_chart_radius);
}

TEST(ClusterShape, LongCylinderHasConsistentAspect) {
  // Radius 1, length 12: with the default cap (R = 0.09 sqrt(75.4) = 0.78) the charts are about
  // 2R = 1.56 across, many around and along, and they should all look alike.
  const Mesh mesh = shapes::cylinder(48, 200, 1.0, 12.0);
  const Clustering c = cluster_and_check("cylinder 48x200, length 12", mesh);
  std::vector<double> ratio;
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const auto& cl = c.clusters[k];
    ratio.push_back(extent_ratio(cl));
    note(
        "long cylinder: cluster %zu: %zu faces, extent %.4f x %.4f, ratio %.3f, rectangularity "
        "%.3f",
        k, cl.faces.size(), cl.extent.x(), cl.extent.y(), ratio.back(), cl.rectangularity);
  }
  double mean = 0.0;
  for (double r : ratio) mean += r / static_cast<double>(ratio.size());
  double var = 0.0;
  for (double r : ratio) var += (r - mean) * (r - mean) / static_cast<double>(ratio.size());
  const double cv = mean > 0.0 ? std::sqrt(var) / mean : 0.0;
  std::vector<double> sorted = ratio;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double p90 = sorted[sorted.size() * 9 / 10];
  note(
      "long cylinder: %zu clusters, extent ratio mean %.3f, cv %.4f, median %.3f, p90 %.3f, max "
      "%.3f",
      ratio.size(), mean, cv, median, p90, sorted.back());
  // Measured (two builds of the clusterer): 53-54 clusters, mean ratio 1.42-1.44, median 1.27,
  // p90 1.77, cv 0.41-0.52. The bulk lies in [1.0, 1.9]; the cv is dominated by two or three late
  // gap seeds by the open ends (ratios 3.5-5.6). A cv of 0.65 still fails when a tenth of the
  // charts become strips (ratio 5 against 1.3), and the median and p90 bounds fail when the
  // charts are all elongated alike (strips around or along the cylinder), which the cv alone
  // would not see.
  EXPECT_GE(c.clusters.size(), 20U);
  EXPECT_LT(cv, 0.65);
  EXPECT_LT(median, 1.5);
  EXPECT_LT(p90, 2.2);
}

// -- the shared meshes -------------------------------------------------------------------------

#if RECTATLAS_TEST_ASAN
// Under AddressSanitizer the large ones take minutes each: the three smallest only.
const char* const kShared[] = {"spot.obj", "fandisk.obj", "demosthenes-low-res.obj"};
#else
const char* const kShared[] = {"stanford-bunny.obj", "horse.obj",  "gargoyle.obj",
                               "dragon.obj",         "feline.obj", "demosthenes-low-res.obj",
                               "fandisk.obj",        "spot.obj"};
#endif

class ClusterShared : public ::testing::TestWithParam<const char*> {};

TEST_P(ClusterShared, ClustersWithinBounds) {
  const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/" + GetParam();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const Mesh mesh = io::read_mesh(path).mesh;
  const ClusterOptions o;
  const Clustering c = cluster_and_check(GetParam(), mesh, o);
  // The target (measured 2026-12-21: 0.07% fandisk to 1.35% horse).
  EXPECT_LT(c.stats.unassigned_fraction_before_final, 0.02);
  // Dragon has the most: 432 (the paper 164 on its 150K-triangle dragon).
  EXPECT_GE(c.clusters.size(), 10U);
  EXPECT_LE(c.clusters.size(), 500U);
}

std::string shared_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string s = info.param;
  s = s.substr(0, s.find('.'));
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(ClusterSharedMeshes, ClusterShared, ::testing::ValuesIn(kShared),
                         shared_name);

}  // namespace
}  // namespace rectatlas
