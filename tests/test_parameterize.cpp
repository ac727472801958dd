// Phase II as one call: chart::parameterize and its invariant checker.

#include <rectatlas/chart/chart.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "helpers.h"
#include "two_charts.h"

namespace rectatlas {
namespace {

chart::ChartSet run(const Mesh& mesh, double chart_size, chart::ChartOptions o = {}) {
  cluster::ClusterOptions co;
  co.max_chart_radius = chart_size;
  return chart::parameterize(mesh, cluster::cluster(mesh, co), o);
}

TEST(Parameterize, CubeGivesSixSquareChartsWithStretchEfficiencyOne) {
  chart::ChartOptions o;
  o.texels_per_unit = 16.0;
  const chart::ChartSet cs = run(shapes::cube(8), 0.0, o);
  ASSERT_EQ(cs.rectangles.size(), 6U);
  for (const chart::ChartRectangle& r : cs.rectangles) {
    EXPECT_EQ(r.width, r.height);
    EXPECT_GE(r.width, 2);
  }
  EXPECT_EQ(chart::check_chart_set(cs), "");
  EXPECT_NEAR(cs.stats.stretch_optimized.efficiency, 1.0, 1e-9);
  EXPECT_EQ(cs.stats.gamma_attempts, 1);
  EXPECT_DOUBLE_EQ(cs.gamma, 16.0);
}

TEST(Parameterize, LowPolyBoxWithTheDefaultsGetsOneChartPerSide) {
  // A 10 × 1 × 1 box of 12 triangles. Its faces are larger than the default size cap: every
  // face got a seed and each cluster was held to its centre face, and a single triangle maps to
  // a rectangle only through inserted vertices (10 charts, SE 0.02 before).
  Mesh box = shapes::cube(1);
  for (Vertex v : box.vertices())
    box.position(v) = box.position(v).cwiseProduct(Eigen::Vector3d(5.0, 0.5, 0.5));
  const chart::ChartSet cs = chart::parameterize(box, cluster::cluster(box, {}), {});
  EXPECT_EQ(chart::check_chart_set(cs), "");
  EXPECT_EQ(cs.rectangles.size(), 6U);
  EXPECT_GT(cs.stats.stretch_optimized.efficiency, 0.99);
}

TEST(Parameterize, FannedDiscIsOneChart) {
  // A flat disc of 256 triangles fanned from its centre. Seeded like any other region, its
  // clusters were wedges with their apex at the centre, which Phase II squashed, split and
  // squashed again: 13 charts at SE 0.03 (16 at SE 0.17 with the low-poly seed rules alone). The
  // centre's fan now gets a seed of its own and becomes one chart.
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d::Zero()};
  std::vector<std::array<Index, 3>> t;
  const int n = 256;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    p.emplace_back(std::cos(a), std::sin(a), 0.0);
    t.push_back({0, static_cast<Index>(1 + i), static_cast<Index>(1 + (i + 1) % n)});
  }
  const Mesh disc = Mesh::from_triangles(p, t);
  const chart::ChartSet cs = chart::parameterize(disc, cluster::cluster(disc, {}), {});
  EXPECT_EQ(chart::check_chart_set(cs), "");
  EXPECT_EQ(cs.rectangles.size(), 1U);
  EXPECT_GT(cs.stats.stretch_optimized.efficiency, 0.8);
}

// A quarter of a cylinder: developable, so a rectangle holds it almost without stretch.
Mesh cylinder_strip(int n_around, int n_along) {
  std::vector<Eigen::Vector3d> p;
  std::vector<std::array<Index, 3>> t;
  for (int j = 0; j <= n_along; ++j)
    for (int i = 0; i <= n_around; ++i) {
      const double a = 0.5 * std::numbers::pi * i / n_around;
      p.emplace_back(std::cos(a), std::sin(a), 1.5 * j / n_along);
    }
  const auto id = [&](int i, int j) { return static_cast<Index>(j * (n_around + 1) + i); };
  for (int j = 0; j < n_along; ++j)
    for (int i = 0; i < n_around; ++i) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return Mesh::from_triangles(p, t);
}

TEST(Parameterize, DevelopableStripIsNearlyIsometric) {
  chart::ChartOptions o;
  o.resolution = 256;
  const chart::ChartSet cs = run(cylinder_strip(40, 30), 0.0, o);
  EXPECT_EQ(chart::check_chart_set(cs), "");
  EXPECT_GE(cs.stats.stretch_optimized.efficiency, 0.98) << cs.rectangles.size() << " charts";
}

TEST(Parameterize, OrganicShapeHoldsTheInvariantsAndOptimizationHelps) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 5000);
  const chart::ChartSet cs = run(mesh, 0.09);
  EXPECT_EQ(chart::check_chart_set(cs), "");
  EXPECT_EQ(cs.stats.stretch_optimized.flipped, 0U);
  EXPECT_GT(cs.stats.stretch_optimized.efficiency, cs.stats.stretch_embedded.efficiency);
  EXPECT_GT(cs.stats.stretch_optimized.efficiency, 0.6);
  // Every refined face maps back to an input face.
  ASSERT_EQ(cs.source_face.size(), cs.mesh.num_faces());
  for (Face f : cs.source_face) EXPECT_LT(f.idx(), mesh.num_faces());
  EXPECT_EQ(cs.mesh.num_vertices(), mesh.num_vertices() + cs.stats.vertices_inserted);
}

TEST(Parameterize, ResolutionSetsTheTexelBudget) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kTorus, 4000);
  for (const int n : {256, 1024}) {
    chart::ChartOptions o;
    o.resolution = n;
    const chart::ChartSet cs = run(mesh, 0.09, o);
    double blocks = 0.0;
    for (const chart::ChartRectangle& r : cs.rectangles)
      blocks += static_cast<double>(r.width + 1) * static_cast<double>(r.height + 1);
    EXPECT_NEAR(blocks / (o.packing_fill * n * n), 1.0, 0.1) << n;
  }
}

TEST(Parameterize, OneQuadWideStripGetsChartsThatFitTheResolution) {
  // Phase I used to leave this strip to one 18.7-unit cluster: a 20 × 37326 texel chart, which
  // no atlas of about 1024² holds (max_aspect 2 made it 18664 × 37327, PE 0.001).
  const Mesh mesh = shapes::grid(2000, 1, 20.0, 0.01);
  const chart::ChartSet cs = run(mesh, 0.09);
  EXPECT_EQ(chart::check_chart_set(cs), "");
  for (const chart::ChartRectangle& r : cs.rectangles)
    EXPECT_LE(std::max(r.width, r.height), 1024) << r.width << " x " << r.height;
}

TEST(Parameterize, DeterministicWhateverTheThreadCount) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 4000);
  const cluster::Clustering c = cluster::cluster(mesh);
  chart::ChartOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const chart::ChartSet a = chart::parameterize(mesh, c, one);
  const chart::ChartSet b = chart::parameterize(mesh, c, two);
  ASSERT_EQ(a.corner_uv.size(), b.corner_uv.size());
  for (std::size_t f = 0; f < a.corner_uv.size(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.corner_uv[f][k], b.corner_uv[f][k]) << f;
}

// A sphere as two hemispheres, flattened by projection: each chart's loop is one segment.
cluster::Clustering hemispheres(const Mesh& sphere) {
  return test::two_charts(
      sphere, [](const Eigen::Vector3d& centre) -> Index { return centre.z() > 0.0 ? 0 : 1; },
      [](const Eigen::Vector3d& p, Index k) -> Eigen::Vector2d {
        return {p.x(), k == 0 ? p.y() : -p.y()};
      });
}

// The horse and its default clustering, made once for the tests below.
struct Horse {
  Mesh mesh;
  cluster::Clustering clustering;
};
const Horse& horse() {
  static const Horse h = [] {
    Horse x{io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/horse.obj").mesh, {}};
    x.clustering = cluster::cluster(x.mesh);
    return x;
  }();
  return h;
}

// Split rounds reuse the solves of unchanged charts; the result must be what solving every chart
// again gives, bit for bit. The horse's default clustering has charts that collapse and are split.
TEST(Parameterize, ReusedEmbeddingsChangeNothing) {
  if (RECTATLAS_TEST_ASAN) GTEST_SKIP() << "Release only: a 97K-triangle mesh";
  const Mesh& m = horse().mesh;
  const cluster::Clustering& c = horse().clustering;
  chart::ChartOptions o;
  const chart::ChartSet reused = chart::parameterize(m, c, o);
  o.reuse_embeddings = false;
  const chart::ChartSet fresh = chart::parameterize(m, c, o);
  ASSERT_GE(reused.stats.split_rounds, 1) << "no split round: the test proves nothing";
  EXPECT_GT(reused.stats.embeddings_reused, 0U);
  EXPECT_EQ(fresh.stats.embeddings_reused, 0U);
  ASSERT_EQ(reused.corner_uv.size(), fresh.corner_uv.size());
  EXPECT_TRUE(reused.corner_uv == fresh.corner_uv);
  EXPECT_EQ(reused.stats.stretch_optimized.efficiency, fresh.stats.stretch_optimized.efficiency);
}

TEST(Parameterize, SplittingStretchedChartsHelpsTheDragon) {
  // Dragon's default clustering has charts whose own SE after the embedding is below 0.05
  // (thin, curled scales): split, SE 0.755 -> 0.767 with 59 more charts (measured 2026-12-21;
  // on an earlier horse clustering one chart with SE 0.06 held 47% of the excess stretch, and
  // the split took the horse from 0.684 to 0.814).
  if (RECTATLAS_TEST_ASAN) GTEST_SKIP() << "Release only: a 100K-triangle mesh";
  const Mesh dragon = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/dragon.obj").mesh;
  const cluster::Clustering c = cluster::cluster(dragon);
  chart::ChartOptions o;
  const chart::ChartSet split = chart::parameterize(dragon, c, o);
  o.split_below_se = 0.0;
  const chart::ChartSet whole = chart::parameterize(dragon, c, o);
  EXPECT_GT(split.stats.charts_split, whole.stats.charts_split);
  EXPECT_GT(split.stats.stretch_optimized.efficiency,
            whole.stats.stretch_optimized.efficiency + 0.005);
  EXPECT_EQ(chart::check_chart_set(split), "");
}

TEST(Parameterize, SplitsChartsStretchedBelowTheThreshold) {
  // A sphere in three clusters (no size cap; its poles seeded first), with §5.2's corners
  // alone. Each chart's own SE after the embedding is above 0.2 (measured), so thresholds up to
  // 0.2 split nothing; at 0.9 every chart of 64 faces or more is split until none is left below
  // it or the rounds run out, and the result is still a valid chart set. (Splitting these
  // charts makes SE worse, 0.60 → 0.36: the default is 0.05.)
  const Mesh sphere = shapes::sphere(32, 16);
  cluster::ClusterOptions co;
  co.max_chart_radius = 0.0;
  const cluster::Clustering c = cluster::cluster(sphere, co);
  chart::ChartOptions o;
  o.resolution = 256;
  o.corners.lower_left_candidates = 0;
  for (const double threshold : {0.0, 0.05, 0.2}) {
    o.split_below_se = threshold;
    const chart::ChartSet cs = chart::parameterize(sphere, c, o);
    EXPECT_EQ(cs.stats.charts_split, 0U) << threshold;
    EXPECT_EQ(cs.rectangles.size(), c.clusters.size()) << threshold;
  }
  o.split_below_se = 0.9;
  const chart::ChartSet split = chart::parameterize(sphere, c, o);
  EXPECT_GT(split.stats.charts_split, 0U);
  EXPECT_EQ(split.rectangles.size(), c.clusters.size() + split.stats.charts_split);
  EXPECT_EQ(chart::check_chart_set(split), "");
  o.split_below_se = 1.5;
  EXPECT_THROW(chart::parameterize(sphere, c, o), UsageError);
}

TEST(Parameterize, OneSegmentChartsFitAtAnyGamma) {
  const Mesh sphere = shapes::sphere(32, 16);
  const cluster::Clustering c = hemispheres(sphere);
  ASSERT_EQ(cluster::check_clustering(sphere, c), "");
  for (const double gamma : {0.1, 3.0, 40.0}) {
    chart::ChartOptions o;
    o.texels_per_unit = gamma;
    o.max_gamma_attempts = 1;
    const chart::ChartSet cs = chart::parameterize(sphere, c, o);
    EXPECT_EQ(cs.stats.gamma_attempts, 1);
    ASSERT_GE(cs.rectangles.size(), 2U);
    EXPECT_EQ(chart::check_chart_set(cs), "") << gamma;
  }
}

TEST(Parameterize, RejectsBadOptions) {
  const Mesh mesh = shapes::cube(2);
  const cluster::Clustering c = cluster::cluster(mesh);
  chart::ChartOptions o;
  o.texels_per_unit = -1.0;
  EXPECT_THROW(chart::parameterize(mesh, c, o), UsageError);
  o = {};
  o.gamma_growth = 1.0;
  EXPECT_THROW(chart::parameterize(mesh, c, o), UsageError);
  o = {};
  o.resolution = 1;
  EXPECT_THROW(chart::parameterize(mesh, c, o), UsageError);
  o = {};
  o.fair_min_turn_degrees = 180.0;
  EXPECT_THROW(chart::parameterize(mesh, c, o), UsageError);
  EXPECT_THROW(chart::parameterize(shapes::cube(3), c, {}), UsageError);
}

TEST(Parameterize, CheckerCatchesBrokenCharts) {
  const chart::ChartSet good = run(shapes::make_shape(shapes::Shape::kCreature, 2000), 0.09);
  ASSERT_EQ(chart::check_chart_set(good), "");
  {
    chart::ChartSet bad = good;
    std::swap(bad.corner_uv[0][0], bad.corner_uv[0][1]);  // mirrored face
    EXPECT_NE(chart::check_chart_set(bad).find("UV area"), std::string::npos);
  }
  {
    chart::ChartSet bad = good;
    bad.corner_uv[0][0].x() += 1e6;  // outside its rectangle
    EXPECT_NE(chart::check_chart_set(bad), "");
  }
  {
    // Shift one side of a shared segment's inner vertex along its side: invariant 3 breaks.
    chart::ChartSet bad = good;
    const chart::Segment* seg = nullptr;
    for (const chart::Segment& s : bad.borders.segments)
      if (s.other_chart != kInvalidIndex && s.other_chart != s.chart && s.halfedges.size() >= 2) {
        seg = &s;
        break;
      }
    ASSERT_NE(seg, nullptr);
    const Halfedge h = seg->halfedges[1];
    const Face f = bad.mesh.face(h);
    const Vertex v = bad.mesh.from_vertex(h);
    auto& uv = bad.corner_uv[f.idx()][bad.mesh.corner_index(f, v)];
    const Eigen::Vector2d before = uv;
    // Move it a tenth of a texel along whichever axis keeps it on its side.
    const chart::ChartRectangle& r = bad.rectangles[seg->chart];
    const bool horizontal = std::abs(before.y()) < 1e-9 || std::abs(before.y() - r.height) < 1e-9;
    (horizontal ? uv.x() : uv.y()) += 0.1;
    const std::string problem = chart::check_chart_set(bad);
    EXPECT_NE(problem, "");
  }
}

}  // namespace
}  // namespace rectatlas
