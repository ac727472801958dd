#include <rectatlas/chart/embed.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/param/stretch.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>

namespace rectatlas {
namespace {

struct Charted {
  Mesh mesh;
  cluster::Clustering clustering;
  chart::Borders borders;
  chart::CornerResult corners;
  chart::RectangleEmbedding embedding;
};

Charted chart_all(const Mesh& input, double gamma, const cluster::ClusterOptions& options = {}) {
  Charted c{input, cluster::cluster(input, options), {}, {}, {}};
  for (int tries = 0; tries < 6; ++tries, gamma *= 2.0) {
    c.mesh = input;
    c.clustering = cluster::cluster(input, options);
    c.borders = chart::find_borders(c.mesh, c.clustering);
    chart::assign_texel_lengths(c.borders, gamma);
    c.corners = chart::place_corners(c.mesh, c.clustering, c.borders);
    if (c.corners.ok) break;
  }
  EXPECT_TRUE(c.corners.ok) << c.corners.reason;
  if (c.corners.ok) c.embedding = chart::embed_charts(c.mesh, c.clustering, c.borders, c.corners);
  return c;
}

std::vector<std::array<Eigen::Vector3d, 3>> face_points(const Mesh& mesh) {
  std::vector<std::array<Eigen::Vector3d, 3>> p;
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    p.push_back({mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2])});
  }
  return p;
}

// Invariant 2 of docs/architecture.md for every chart: positive texel area, inside the rectangle.
void expect_inside_rectangles(const Charted& c) {
  EXPECT_EQ(c.embedding.flipped, 0U);
  for (Face f : c.mesh.faces()) {
    const auto& r = c.corners.charts[c.clustering.face_cluster[f.idx()]];
    for (const auto& u : c.embedding.corner_uv[f.idx()]) {
      EXPECT_GE(u.x(), -1e-9);
      EXPECT_GE(u.y(), -1e-9);
      EXPECT_LE(u.x(), static_cast<double>(r.width) + 1e-9);
      EXPECT_LE(u.y(), static_cast<double>(r.height) + 1e-9);
    }
  }
  EXPECT_EQ(cluster::check_clustering(c.mesh, c.clustering), "");
  EXPECT_EQ(chart::check_borders(c.mesh, c.clustering, c.borders), "");
  EXPECT_EQ(c.mesh.check_invariants(), "");
}

TEST(ChartEmbed, RectanglePointWalksTheSidesCounterClockwise) {
  EXPECT_EQ(chart::rectangle_point(0.0, 4, 2), Eigen::Vector2d(0, 0));
  EXPECT_EQ(chart::rectangle_point(3.0, 4, 2), Eigen::Vector2d(3, 0));
  EXPECT_EQ(chart::rectangle_point(5.0, 4, 2), Eigen::Vector2d(4, 1));
  EXPECT_EQ(chart::rectangle_point(7.0, 4, 2), Eigen::Vector2d(3, 2));
  EXPECT_EQ(chart::rectangle_point(11.0, 4, 2), Eigen::Vector2d(0, 1));
}

TEST(ChartEmbed, CubeSidesAreSquaresWithStretchEfficiencyOne) {
  cluster::ClusterOptions o;
  o.max_chart_radius = 0.0;
  const Mesh cube = shapes::cube(8);
  const Charted c = chart_all(cube, 4.0, o);
  ASSERT_TRUE(c.corners.ok);
  ASSERT_EQ(c.clustering.clusters.size(), 6U);
  expect_inside_rectangles(c);
  EXPECT_EQ(c.embedding.crossing_edges_split, 0U);
  EXPECT_EQ(c.embedding.slivers, 0U);
  for (const auto& r : c.corners.charts) {
    EXPECT_EQ(r.width, 8);
    EXPECT_EQ(r.height, 8);
  }
  const auto s = param::stretch_summary(face_points(c.mesh), c.embedding.corner_uv);
  EXPECT_NEAR(s.efficiency, 1.0, 1e-9);
  EXPECT_NEAR(s.max_linf, 1.0, 1e-9) << "after normalization an isometry up to scale";
}

TEST(ChartEmbed, OrganicShapeHasNoFlipAndStaysInItsRectangles) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 5000);
  const Charted c = chart_all(mesh, 200.0 / std::sqrt(mesh::total_area(mesh)));
  ASSERT_TRUE(c.corners.ok);
  expect_inside_rectangles(c);
  EXPECT_EQ(c.embedding.slivers, 0U);
  const auto s = param::stretch_summary(face_points(c.mesh), c.embedding.corner_uv);
  EXPECT_EQ(s.flipped, 0U);
  // Before the stretch optimization of §5.4 coarse charts hold slivers along their sides, so SE
  // is low (0.07 here); only its finiteness is asserted until the optimization exists.
  EXPECT_GT(s.efficiency, 0.0);
}

TEST(ChartEmbed, SharedMeshSpot) {
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj").mesh;
  const Charted c = chart_all(mesh, 400.0 / std::sqrt(mesh::total_area(mesh)));
  ASSERT_TRUE(c.corners.ok);
  expect_inside_rectangles(c);
  const auto s = param::stretch_summary(face_points(c.mesh), c.embedding.corner_uv);
  EXPECT_EQ(s.flipped, 0U);
  EXPECT_GT(s.efficiency, 0.0);
}

}  // namespace
}  // namespace rectatlas
