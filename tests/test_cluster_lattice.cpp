// Lattice seeds along a cross field (cluster/cross_field.h, cluster/lattice_seeds.h).

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cluster/cross_field.h"
#include "cluster/growth.h"
#include "cluster/lattice_seeds.h"
#include "helpers.h"

namespace rectatlas {
namespace {

TEST(ClusterLattice, StraightWalkOnAFlatGridGoesStraight) {
  const Mesh mesh = shapes::grid(20, 20, 10.0, 10.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  Face start;
  for (Face f : mesh.faces())
    if ((cache.centroid[f.idx()] - Eigen::Vector3d(2.0, 3.0, 0.0)).norm() < 0.3) start = f;
  ASSERT_TRUE(start.is_valid());
  const Eigen::Vector3d p = cache.centroid[start.idx()];
  const Eigen::Vector3d d = Eigen::Vector3d(3.0, 4.0, 0.0).normalized();
  const cluster::detail::Walk w = cluster::detail::walk_straight(cache, start, p, d, 5.0);
  ASSERT_TRUE(w.ok);
  EXPECT_LT((w.point - (p + 5.0 * d)).norm(), 1e-9);
  EXPECT_LT((w.direction - d).norm(), 1e-9);
  const auto q = cache.points(w.face);
  const Eigen::Vector3d lo = q[0].cwiseMin(q[1]).cwiseMin(q[2]),
                        hi = q[0].cwiseMax(q[1]).cwiseMax(q[2]);
  EXPECT_TRUE((w.point.array() >= lo.array() - 1e-9).all() &&
              (w.point.array() <= hi.array() + 1e-9).all());
  // Off the grid's edge the walk fails.
  EXPECT_FALSE(cluster::detail::walk_straight(cache, start, p, d, 20.0).ok);
}

TEST(ClusterLattice, StraightWalkFromAPointOnAnEdgeGoesIntoItsFace) {
  // Started on one of its face's edges, pointing into the face, the walk must not leave across
  // that edge at distance 0 (into the neighbour, pointing backwards).
  const Mesh mesh = shapes::grid(20, 20, 10.0, 10.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  int walks = 0;
  for (Face f : mesh.faces()) {
    const auto q = cache.points(f);
    const Eigen::Vector3d mid = 0.5 * (q[0] + q[1]);
    const Eigen::Vector3d inwards = (cache.centroid[f.idx()] - mid).normalized();
    if (mid.x() < 3.0 || mid.x() > 7.0 || mid.y() < 3.0 || mid.y() > 7.0) continue;
    const cluster::detail::Walk w = cluster::detail::walk_straight(cache, f, mid, inwards, 2.0);
    ASSERT_TRUE(w.ok) << "face " << f.idx();
    EXPECT_LT((w.point - (mid + 2.0 * inwards)).norm(), 1e-9) << "face " << f.idx();
    ++walks;
  }
  EXPECT_GT(walks, 100);
}

TEST(ClusterLattice, StraightWalkAroundACylinderComesBack) {
  // Unfolded, the cylinder's quads make a strip of rectangles as wide as the 96-gon's sides: a
  // walk across them comes back to where it started after the polygon's perimeter.
  const Mesh mesh = shapes::cylinder(96, 10, 1.0, 4.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  const Face start(0);
  const Eigen::Vector3d p = cache.centroid[0];
  const auto q = cache.points(start);
  const Eigen::Vector3d n = (q[1] - q[0]).cross(q[2] - q[0]).normalized();
  const Eigen::Vector3d d = Eigen::Vector3d::UnitZ().cross(n).normalized();
  const double perimeter = 96.0 * 2.0 * std::sin(std::numbers::pi / 96.0);
  const cluster::detail::Walk w = cluster::detail::walk_straight(cache, start, p, d, perimeter);
  ASSERT_TRUE(w.ok);
  EXPECT_LT((w.point - p).norm(), 1e-9);
  EXPECT_LT((w.direction - d).norm(), 1e-9);
}

TEST(ClusterLattice, FieldOnAFlatSheetFollowsItsOutline) {
  // A plane has no curvature to follow: its boundary sets the field, along the square's sides.
  const Mesh mesh = shapes::grid(30, 30, 10.0, 10.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  const cluster::detail::CrossField field = cluster::detail::cross_field(cache, 2.0);
  for (Face f : mesh.faces()) {
    const Eigen::Vector3d& d = field.direction[f.idx()];
    EXPECT_NEAR(d.norm(), 1.0, 1e-9);
    EXPECT_GT(std::max(std::abs(d.x()), std::abs(d.y())), std::cos(5.0 * std::numbers::pi / 180.0))
        << "face " << f.idx() << ": " << d.transpose();
  }
}

TEST(ClusterLattice, FieldOnACylinderFollowsItsAxis) {
  // The principal directions of a cylinder are its axis and its circles.
  const Mesh mesh = shapes::cylinder(48, 24, 1.0, 3.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  const cluster::detail::CrossField field = cluster::detail::cross_field(cache, 1.0);
  for (Face f : mesh.faces()) {
    const double along = std::abs(field.direction[f.idx()].z());
    EXPECT_TRUE(along > 0.99 || along < 0.01) << "face " << f.idx() << ": " << along;
  }
}

TEST(ClusterLattice, SeedsOfAFlatGridLieOnASquareLattice) {
  const Mesh mesh = shapes::grid(60, 60, 12.0, 12.0);
  const cluster::detail::MeshCache cache(mesh, 80.0, 0.0);
  // A flat grid has no curvature: the field is whatever is smoothest, one direction throughout.
  const cluster::detail::CrossField field = cluster::detail::cross_field(cache, 1.0);
  const std::vector<Index> none(mesh.num_faces(), kInvalidIndex);
  const double spacing = 2.0;
  const std::vector<Face> seeds = cluster::detail::lattice_seeds(cache, field, none, spacing);
  // About one per spacing² (144 / 4 = 36), none nearer than 0.6 × spacing less a face's reach,
  // and each with a neighbour about one spacing away.
  EXPECT_GE(seeds.size(), 25U);
  EXPECT_LE(seeds.size(), 49U);
  const double face = 12.0 / 60.0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    double nearest = 1e300;
    for (std::size_t j = 0; j < seeds.size(); ++j)
      if (i != j)
        nearest = std::min(
            nearest, (cache.centroid[seeds[i].idx()] - cache.centroid[seeds[j].idx()]).norm());
    EXPECT_GT(nearest, 0.6 * spacing - 2.0 * face) << "seed " << i;
    EXPECT_LT(nearest, spacing + 2.0 * face) << "seed " << i;
  }
  // Deterministic.
  EXPECT_EQ(cluster::detail::lattice_seeds(cache, field, none, spacing), seeds);
}

TEST(ClusterLattice, ClusteringIsValidAndTheSameOnAnyThreadCount) {
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/fandisk.obj").mesh;
  cluster::ClusterOptions o;
  o.seeding.lattice_seeds = true;
  o.threads = 1;
  const cluster::Clustering one = cluster::cluster(mesh, o);
  o.threads = 2;
  const cluster::Clustering two = cluster::cluster(mesh, o);
  EXPECT_EQ(cluster::check_clustering(mesh, one), "");
  EXPECT_EQ(one.face_cluster, two.face_cluster);
  EXPECT_GT(one.stats.seconds_field, 0.0);
  // Measured: 61 clusters with the lattice, 93 without.
  const cluster::Clustering plain = cluster::cluster(mesh);
  EXPECT_LT(one.clusters.size() + 10, plain.clusters.size());
  EXPECT_EQ(plain.stats.seconds_field, 0.0);
}

TEST(ClusterLattice, BadSmoothingIsRefused) {
  const Mesh mesh = shapes::grid(4, 4, 1.0, 1.0);
  cluster::ClusterOptions o;
  o.seeding.field_smoothing = -1.0;
  try {
    (void)cluster::cluster(mesh, o);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("field_smoothing -1 must be positive and finite"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rectatlas
