#include <rectatlas/chart/borders.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "helpers.h"

namespace rectatlas {
namespace {

struct Result {
  cluster::Clustering clustering;
  chart::Borders borders;
};

Result borders_of(const Mesh& mesh, const cluster::ClusterOptions& options = {}) {
  Result r{cluster::cluster(mesh, options), {}};
  EXPECT_EQ(cluster::check_clustering(mesh, r.clustering), "");
  r.borders = chart::find_borders(mesh, r.clustering);
  EXPECT_EQ(chart::check_borders(mesh, r.clustering, r.borders), "");
  EXPECT_EQ(r.borders.loops.size(), r.clustering.clusters.size());
  return r;
}

// Each shared segment is walked once forwards and once backwards; a boundary one only forwards.
void expect_two_sides(const chart::Borders& b) {
  std::vector<int> forward(b.segments.size(), 0), backward(b.segments.size(), 0);
  for (const auto& loop : b.loops)
    for (const auto& st : loop) ++(st.reversed ? backward : forward)[st.segment];
  for (std::size_t i = 0; i < b.segments.size(); ++i) {
    EXPECT_EQ(forward[i], 1) << "segment " << i;
    EXPECT_EQ(backward[i], b.segments[i].other_chart == kInvalidIndex ? 0 : 1) << "segment " << i;
  }
}

TEST(ChartBorders, CubeHasTwelveSegmentsAndEightFixedCorners) {
  cluster::ClusterOptions o;
  o.max_chart_radius = 0.0;  // one chart per side (the default size cap splits the sides)
  const Mesh mesh = shapes::cube(6);
  const Result r = borders_of(mesh, o);
  ASSERT_EQ(r.clustering.clusters.size(), 6U);
  EXPECT_EQ(r.borders.segments.size(), 12U);
  for (const auto& loop : r.borders.loops) EXPECT_EQ(loop.size(), 4U);
  for (const auto& s : r.borders.segments) {
    EXPECT_NEAR(s.length, 2.0, 1e-12);
    EXPECT_NE(s.other_chart, kInvalidIndex);
    EXPECT_NE(s.other_chart, s.chart);
    EXPECT_EQ(s.halfedges.size(), 6U);
  }
  const auto fixed = std::count(r.borders.fixed.begin(), r.borders.fixed.end(), 1);
  EXPECT_EQ(fixed, 8);
  for (Vertex v : mesh.vertices()) {
    if (r.borders.fixed[v.idx()] != 0) {
      EXPECT_EQ(mesh.position(v).cwiseAbs().minCoeff(), 1.0) << "only cube corners are fixed";
    }
  }
  expect_two_sides(r.borders);
}

TEST(ChartBorders, SingleChartOnAGridIsOneBoundarySegment) {
  cluster::ClusterOptions o;
  o.max_chart_radius = 0.0;
  const Mesh mesh = shapes::grid(12, 8, 3.0, 2.0);
  const Result r = borders_of(mesh, o);
  ASSERT_EQ(r.borders.loops.size(), 1U);
  ASSERT_EQ(r.borders.loops[0].size(), 1U);
  const chart::Segment& s = r.borders.segments[r.borders.loops[0][0].segment];
  EXPECT_EQ(s.other_chart, kInvalidIndex);
  EXPECT_NEAR(s.length, 10.0, 1e-12);
  EXPECT_EQ(s.start, s.end);
  EXPECT_EQ(s.start, Vertex(0)) << "a loop with no neighbour is cut at its lowest vertex";
  EXPECT_EQ(std::count(r.borders.fixed.begin(), r.borders.fixed.end(), 1), 1);
}

TEST(ChartBorders, TexelLengthsAreEvenAndShared) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 5000);
  Result r = borders_of(mesh);
  expect_two_sides(r.borders);
  chart::assign_texel_lengths(r.borders, 37.0);
  for (const auto& s : r.borders.segments) {
    EXPECT_GE(s.texels, 2);
    EXPECT_EQ(s.texels % 2, 0);
    EXPECT_LE(std::abs(static_cast<double>(s.texels) - 37.0 * s.length), 1.0 + 1e-9)
        << "nearest even integer, unless raised to 2";
  }
  for (std::int64_t p : chart::loop_perimeters(r.borders)) EXPECT_EQ(p % 2, 0);
  EXPECT_THROW(chart::assign_texel_lengths(r.borders, 0.0), UsageError);
  EXPECT_THROW(chart::assign_texel_lengths(r.borders, -1.0), UsageError);
}

TEST(ChartBorders, BalancedTexelLengthsCarryOverSettledCharts) {
  // The cube's six sides, 12 segments of length 2. At γ = 10 each side's perimeter is 80 texels;
  // side 0 asks for 160, the others for 80.
  cluster::ClusterOptions o;
  o.max_chart_radius = 0.0;
  Result r = borders_of(shapes::cube(6), o);
  ASSERT_EQ(r.borders.loops.size(), 6U);
  std::vector<double> target(6, 80.0);
  target[0] = 160.0;
  std::vector<double> factor;
  chart::assign_balanced_texel_lengths(r.borders, 10.0, target, 3.0, &factor);
  ASSERT_EQ(factor.size(), 6U);
  const std::vector<std::int64_t> fresh = chart::loop_perimeters(r.borders);
  EXPECT_GT(fresh[0], 80);
  EXPECT_GT(factor[0], 1.0);
  std::vector<std::int64_t> texels;
  for (const auto& s : r.borders.segments) texels.push_back(s.texels);

  // Side 0 now asks for less; the others are settled and keep their factors, so the segments
  // between two of them keep their texels, and only side 0's own segments change.
  const std::vector<double> before = factor;
  target[0] = 80.0;
  const std::vector<std::uint8_t> settled = {0, 1, 1, 1, 1, 1};
  chart::assign_balanced_texel_lengths(r.borders, 10.0, target, 3.0, &factor, &settled);
  for (std::size_t k = 1; k < 6; ++k) EXPECT_EQ(factor[k], before[k]) << "side " << k;
  EXPECT_LT(factor[0], before[0]);
  EXPECT_LT(chart::loop_perimeters(r.borders)[0], fresh[0]);
  for (std::size_t i = 0; i < r.borders.segments.size(); ++i) {
    const auto& s = r.borders.segments[i];
    if (s.chart != 0 && s.other_chart != 0) {
      EXPECT_EQ(s.texels, texels[i]) << "segment " << i;
    }
    EXPECT_EQ(s.texels % 2, 0);
  }
  const std::vector<double> wrong(5, 1.0);
  std::vector<double> short_factor = wrong;
  EXPECT_THROW(chart::assign_balanced_texel_lengths(r.borders, 10.0, target, 3.0, &short_factor),
               UsageError);
  EXPECT_THROW(chart::assign_balanced_texel_lengths(r.borders, 10.0, wrong), UsageError);
}

TEST(ChartBorders, SelfBorderingChartsWalkTheirSeamTwice) {
  cluster::ClusterOptions o;
  o.seam_fallback = true;
  o.max_chart_radius = 0.3;
  const Mesh mesh = shapes::make_shape(shapes::Shape::kTorus, 5000);
  const Result r = borders_of(mesh, o);
  expect_two_sides(r.borders);
  std::size_t self = 0;
  for (const auto& s : r.borders.segments) self += s.other_chart == s.chart ? 1 : 0;
  EXPECT_GT(self, 0U) << "seams give charts that border themselves";
}

TEST(ChartBorders, OpenMeshesAndSeveralComponents) {
  // Two disjoint unit squares: a soup the repair splits into two components.
  const auto two = test::make_soup(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {3, 0, 0}, {4, 0, 0}, {4, 1, 0}, {3, 1, 0}},
      {{0, 1, 2, 3}, {4, 5, 6, 7}});
  for (const Mesh& mesh :
       {shapes::make_shape(shapes::Shape::kTerrain, 3000), shapes::cylinder(24, 12, 1.0, 3.0),
        shapes::single_triangle(), shapes::tetrahedron(), mesh::repair(two).mesh}) {
    const Result r = borders_of(mesh);
    expect_two_sides(r.borders);
  }
}

TEST(ChartBorders, SharedMeshes) {
  for (const char* name : {"spot.obj", "fandisk.obj", "demosthenes-low-res.obj"}) {
    const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + name).mesh;
    const Result r = borders_of(mesh);
    expect_two_sides(r.borders);
    bool boundary = false;
    for (const auto& s : r.borders.segments) boundary |= s.other_chart == kInvalidIndex;
    EXPECT_EQ(boundary, std::string(name) == "demosthenes-low-res.obj") << name;
  }
}

}  // namespace
}  // namespace rectatlas
