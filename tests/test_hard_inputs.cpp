// Valid but unusual inputs through the whole pipeline (rectatlas::make_atlas): fans of slivers
// around one vertex, one polygon of many sides, a needle, a resolution too low for the charts,
// and the same mesh at other scales. Each has bounds on the work it causes (faces, charts,
// texels; never wall time) and on the quality it gets.

#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "helpers.h"

namespace rectatlas {
namespace {

// A flat unit disc of n triangles around its centre: n slivers with one vertex of valence n.
Mesh fan(std::size_t n) {
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d::Zero()};
  std::vector<std::array<Index, 3>> t;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    p.emplace_back(std::cos(a), std::sin(a), 0.0);
    t.push_back({0, static_cast<Index>(1 + i), static_cast<Index>(1 + (i + 1) % n)});
  }
  return Mesh::from_triangles(std::move(p), t);
}

// A regular polygon of n sides as one face, repaired (triangulated) as a file's would be.
Mesh polygon(std::size_t n) {
  PolygonSoup soup;
  std::vector<std::uint32_t> face;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    soup.positions.emplace_back(std::cos(a), std::sin(a), 0.0);
    face.push_back(static_cast<std::uint32_t>(i));
  }
  soup.add_face(face.data(), face.size());
  return mesh::repair(soup).mesh;
}

void expect_valid(const AtlasResult& r) {
  EXPECT_EQ(chart::check_chart_set(r.charts), "");
  EXPECT_EQ(atlas::check_atlas(r.charts.rectangles, r.atlas), "");
}

TEST(HardInputs, AFanOfSliversIsNotRefinedBeyondItsBudget) {
  // As it is, a fanned disc makes one good chart; refined it would not do better, and the
  // refinement is never made larger than the budget.
  // 4000 spokes take half a minute under ASan, for nothing 1000 do not show.
  for (const std::size_t n : RECTATLAS_TEST_ASAN ? std::vector<std::size_t>{1000}
                                                 : std::vector<std::size_t>{1000, 4000}) {
    SCOPED_TRACE(n);
    const Mesh disc = fan(n);
    const AtlasResult r = make_atlas(disc);
    expect_valid(r);
    EXPECT_TRUE(r.refine.coarse);
    EXPECT_FALSE(r.refine.refined);
    EXPECT_LE(r.charts.mesh.num_faces(), 2 * n);
    EXPECT_GT(r.metrics.stretch_efficiency, 0.85);
    EXPECT_LE(std::max(r.atlas.width, r.atlas.height), 1100);
    AtlasOptions refined;
    refined.refine = kAutoRefineRatio;
    const AtlasResult f = make_atlas(disc, refined);
    expect_valid(f);
    EXPECT_LE(f.mesh.num_faces(), mesh::refine_face_budget(n));
  }
}

TEST(HardInputs, APolygonOfManySidesGetsGoodCharts) {
  // One 255-gon triangulates into a fan of slivers from one of its corners; bisected, with
  // the flat slivers flipped as the points come in, it becomes a mesh that maps well.
  const Mesh disc = polygon(255);
  ASSERT_EQ(disc.num_faces(), 253U);
  const AtlasResult r = make_atlas(disc);
  expect_valid(r);
  EXPECT_TRUE(r.refine.refined);
  EXPECT_GT(r.refine.split.edges_flipped, 0U);
  EXPECT_LE(r.mesh.num_faces(), mesh::refine_face_budget(disc.num_faces()));
  EXPECT_GT(r.metrics.stretch_efficiency, 0.8);
  EXPECT_GT(r.metrics.texture_efficiency, 0.7);
  EXPECT_LT(r.charts.rectangles.size(), 150U);
  // Without the flips the same bisection leaves slivers that collapse.
  Mesh plain = disc;
  mesh::bisect_long_edges(plain, {.max_length = r.refine.max_edge, .flip_flat = false});
  Mesh flipped = disc;
  mesh::bisect_long_edges(flipped, {.max_length = r.refine.max_edge});
  const auto thinnest = [](const Mesh& m) {
    double t = 1.0;
    for (Face f : m.faces()) {
      const double l = mesh::longest_edge(m, f);
      t = std::min(t, 2.0 * mesh::face_area(m, f) / (l * l));
    }
    return t;
  };
  EXPECT_GT(thinnest(flipped), 10.0 * thinnest(plain));
  EXPECT_NEAR(mesh::total_area(flipped), mesh::total_area(disc), 1e-12);
}

TEST(HardInputs, ANeedleKeepsTheResolution) {
  // One valid triangle 1e7 times longer than wide: no chart longer than the resolution, and
  // the chart narrower than a texel gets the one-texel minimum width and is reported.
  const Mesh needle = Mesh::from_triangles({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.5, 1e-7, 0.0}},
                                           std::vector<std::array<Index, 3>>{{0, 1, 2}});
  AtlasOptions o;
  o.refine = 0.0;
  const AtlasResult r = make_atlas(needle, o);
  expect_valid(r);
  EXPECT_TRUE(r.charts.stats.gamma_choice.length_capped);
  for (const chart::ChartRectangle& c : r.charts.rectangles)
    EXPECT_LE(std::max(c.width, c.height), 1024);
  EXPECT_LE(std::max(r.atlas.width, r.atlas.height), 1100);
  ASSERT_EQ(r.charts.stats.charts_widened.size(), 1U);
  // With the default refinement: bounded by the budget, and the resolution holds as well.
  const AtlasResult a = make_atlas(needle);
  expect_valid(a);
  EXPECT_LE(a.mesh.num_faces(), mesh::kRefineFloor);
  EXPECT_LE(std::max(a.atlas.width, a.atlas.height), 1100);
}

TEST(HardInputs, AResolutionTooLowForTheChartsIsRaisedAndReported) {
  // A 64-texel atlas cannot give a hundred charts a texel per side; γ is chosen for twice their
  // minimum instead of sinking towards zero, and the choice says so.
  const Mesh creature = shapes::make_shape(shapes::Shape::kCreature, 8000);
  AtlasOptions o;
  o.chart.resolution = 16;
  const AtlasResult low = make_atlas(creature, o);
  expect_valid(low);
  const chart::GammaChoice& g = low.charts.stats.gamma_choice;
  EXPECT_TRUE(g.resolution_raised);
  EXPECT_GT(g.minimum_texels, g.requested_texels / 2.0);
  // The γ reported is the density the rectangles have: about sqrt(texels / area).
  double texels = 0.0;
  for (const chart::ChartRectangle& c : low.charts.rectangles)
    texels += static_cast<double>((c.width + 1) * (c.height + 1));
  const double density = std::sqrt(texels / mesh::total_area(creature));
  EXPECT_GT(low.charts.gamma, 0.3 * density);
  EXPECT_LT(low.charts.gamma, 3.0 * density);
  o.chart.resolution = 1024;
  const AtlasResult fine = make_atlas(creature, o);
  EXPECT_FALSE(fine.charts.stats.gamma_choice.resolution_raised);
  EXPECT_FALSE(fine.charts.stats.gamma_choice.length_capped);
}

TEST(HardInputs, TheSameAtlasAtAnyScale) {
  // A coarse mesh (refined by the default --refine auto) scaled by 1e-4 and by 1e3 and moved,
  // each coordinate rounded anew: the same charts, the same rectangles, the same SE to 1e-9,
  // the density scaled. A UV sphere is the hard case: its exact symmetries make ties that any
  // rounding would break differently, were the pipeline not computing in a canonical frame.
  const Mesh base = shapes::sphere(24, 12);
  const AtlasResult ref = make_atlas(base);
  ASSERT_TRUE(ref.refine.refined);
  for (const double s : {1e-4, 1e3}) {
    SCOPED_TRACE(s);
    Mesh scaled = base;
    for (Vertex v : scaled.vertices())
      scaled.position(v) = s * scaled.position(v) + Eigen::Vector3d(7.0, -3.0, 0.5) * s;
    const AtlasResult r = make_atlas(scaled);
    EXPECT_TRUE(r.refine.refined);
    ASSERT_EQ(r.mesh.num_faces(), ref.mesh.num_faces());
    for (Face f : r.mesh.faces()) ASSERT_EQ(r.mesh.vertices(f), ref.mesh.vertices(f));
    ASSERT_EQ(r.charts.rectangles.size(), ref.charts.rectangles.size());
    EXPECT_EQ(r.charts.clustering.face_cluster, ref.charts.clustering.face_cluster);
    for (std::size_t k = 0; k < r.charts.rectangles.size(); ++k) {
      EXPECT_EQ(r.charts.rectangles[k].width, ref.charts.rectangles[k].width) << k;
      EXPECT_EQ(r.charts.rectangles[k].height, ref.charts.rectangles[k].height) << k;
    }
    EXPECT_NEAR(r.charts.gamma * s, ref.charts.gamma, 1e-9 * ref.charts.gamma);
    EXPECT_NEAR(r.metrics.stretch_efficiency, ref.metrics.stretch_efficiency, 1e-9);
    EXPECT_NEAR(r.metrics.texture_efficiency, ref.metrics.texture_efficiency, 1e-9);
  }
}

TEST(HardInputs, CoordinatesNear1e300And1em300) {
  // Neither the squares of the coordinates nor their products fit a double there; in the
  // canonical frame the box is a box, and its output keeps the input's positions.
  const AtlasResult unit = make_atlas(shapes::cube(2));
  for (const double s : {1e300, 1e-300}) {
    SCOPED_TRACE(s);
    Mesh box = shapes::cube(2);
    for (Vertex v : box.vertices()) box.position(v) *= s;
    const AtlasResult r = make_atlas(box);
    expect_valid(r);
    EXPECT_EQ(r.charts.rectangles.size(), unit.charts.rectangles.size());
    EXPECT_NEAR(r.metrics.stretch_efficiency, unit.metrics.stretch_efficiency, 1e-9);
    EXPECT_TRUE(std::isfinite(r.charts.gamma) && r.charts.gamma > 0.0);
    for (Vertex v : box.vertices()) EXPECT_EQ(r.charts.mesh.position(v), box.position(v));
  }
}

}  // namespace
}  // namespace rectatlas
