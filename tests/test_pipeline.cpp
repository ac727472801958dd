// rectatlas::make_atlas: the whole method in one call, as the CLI's `atlas` runs it.
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "helpers.h"
#include "pipeline/canonical_frame.h"

namespace rectatlas {
namespace {

// Every output of make_atlas() holds the invariants of docs/architecture.md, and its metrics are
// those of its charts and packing.
void expect_valid(const AtlasResult& r) {
  EXPECT_EQ(chart::check_chart_set(r.charts), "");
  EXPECT_EQ(atlas::check_atlas(r.charts.rectangles, r.atlas), "");
  // Measured in the canonical frame, whose positions are within 2^-33 of the input's.
  const atlas::Metrics m = atlas::metrics(r.charts, r.atlas);
  EXPECT_NEAR(r.metrics.stretch_efficiency, m.stretch_efficiency, 1e-8);
  EXPECT_NEAR(r.metrics.texture_efficiency, m.texture_efficiency, 1e-8);
  EXPECT_GE(r.charts.mesh.num_faces(), r.mesh.num_faces());
}

AtlasOptions with_refine(double refine) {
  AtlasOptions o;
  o.refine = refine;
  return o;
}

TEST(MakeAtlas, AutoRefineKeepsTheBetterAtlasOfACoarseMesh) {
  // A 32 x 16 UV sphere is coarse against its charts: bisected, its SE rises from 0.56; the
  // atlas kept is the one of higher TE, and the two TEs are those of the two single runs.
  const Mesh sphere = shapes::sphere(32, 16);
  const AtlasResult plain = make_atlas(sphere, with_refine(0.0));
  const AtlasResult fine = make_atlas(sphere, with_refine(kAutoRefineRatio));
  const AtlasResult chosen = make_atlas(sphere);
  expect_valid(chosen);
  EXPECT_TRUE(chosen.refine.compared);
  EXPECT_TRUE(chosen.refine.refined);
  EXPECT_GT(chosen.refine.mean_longest_edge, kCoarseRatio * chosen.refine.chart_radius);
  ASSERT_TRUE(chosen.refine.te_unrefined && chosen.refine.te_refined);
  EXPECT_DOUBLE_EQ(*chosen.refine.te_unrefined, plain.metrics.texture_efficiency);
  EXPECT_DOUBLE_EQ(*chosen.refine.te_refined, fine.metrics.texture_efficiency);
  EXPECT_DOUBLE_EQ(chosen.metrics.texture_efficiency, fine.metrics.texture_efficiency);
  EXPECT_GT(chosen.metrics.stretch_efficiency, plain.metrics.stretch_efficiency + 0.1);
  // The mesh it ran on is the bisected one: the same surface, more faces, none too long.
  EXPECT_EQ(chosen.refine.faces_before, sphere.num_faces());
  EXPECT_GT(chosen.refine.split.edges_split, 0U);
  EXPECT_EQ(chosen.mesh.num_faces(), sphere.num_faces() + 2 * chosen.refine.split.edges_split);
  EXPECT_LE(chosen.mesh.num_faces(), mesh::refine_face_budget(sphere.num_faces()));
  EXPECT_NEAR(mesh::total_area(chosen.mesh), mesh::total_area(sphere), 1e-9);
  // Longest first: what the face budget left is no longer than where it stopped.
  const double longest =
      chosen.refine.split.stopped ? chosen.refine.split.longest_left : chosen.refine.max_edge;
  for (Edge e : chosen.mesh.edges())
    EXPECT_LE(mesh::edge_length(chosen.mesh, e), longest * (1.0 + 1e-6));

  EXPECT_FALSE(plain.refine.compared);
  EXPECT_FALSE(plain.refine.refined);
  EXPECT_EQ(plain.mesh.num_faces(), sphere.num_faces());
  EXPECT_TRUE(fine.refine.refined);
  EXPECT_FALSE(fine.refine.compared);
}

TEST(MakeAtlas, AutoRefineKeepsTheMeshWhereBisectingLoses) {
  // A 12-triangle box is coarse too, but its six sides are exact squares as they are: with SE
  // 1 there is nothing to gain, and no refined atlas is made.
  const AtlasResult box = make_atlas(shapes::cube(1));
  expect_valid(box);
  EXPECT_TRUE(box.refine.coarse);
  EXPECT_FALSE(box.refine.compared);
  EXPECT_FALSE(box.refine.te_refined);
  EXPECT_FALSE(box.refine.refined);
  EXPECT_EQ(box.mesh.num_faces(), 12U);
  EXPECT_EQ(box.charts.rectangles.size(), 6U);
  EXPECT_DOUBLE_EQ(box.metrics.stretch_efficiency, 1.0);
}

TEST(MakeAtlas, FineMeshIsNotRefined) {
  // Against charts of radius 0.2 × sqrt(area), a 96 × 48 torus is fine.
  const Mesh torus = shapes::torus(96, 48);
  AtlasOptions o;
  o.cluster.max_chart_radius = 0.2;
  const AtlasResult r = make_atlas(torus, o);
  expect_valid(r);
  EXPECT_FALSE(r.refine.compared);
  EXPECT_FALSE(r.refine.refined);
  EXPECT_LE(r.refine.mean_longest_edge, kCoarseRatio * r.refine.chart_radius);
  EXPECT_EQ(r.mesh.num_faces(), torus.num_faces());
  EXPECT_GT(r.metrics.stretch_efficiency, 0.8);
  // Deterministic, and the same as Phase I, Phase II and the packing called one by one on the
  // mesh in the canonical frame; a clustering given is carried into that frame.
  const AtlasResult again = make_atlas(torus, o);
  EXPECT_EQ(again.metrics.stretch_efficiency, r.metrics.stretch_efficiency);
  EXPECT_TRUE(again.charts.corner_uv == r.charts.corner_uv);
  detail::CanonicalFrame frame = detail::canonical_frame(torus);
  const Mesh canonical = detail::to_canonical(torus, frame);
  EXPECT_TRUE(frame.snapped);
  const cluster::Clustering clusters = cluster::cluster(canonical, o.cluster);
  const chart::ChartSet cs = chart::parameterize(canonical, clusters, o.chart);
  EXPECT_TRUE(cs.corner_uv == r.charts.corner_uv);
  const cluster::Clustering input_clusters = cluster::cluster(torus, o.cluster);
  const AtlasResult given = make_atlas(torus, o, &input_clusters);
  EXPECT_TRUE(given.charts.corner_uv ==
              chart::parameterize(canonical, detail::clustering_to_canonical(input_clusters, frame),
                                  o.chart)
                  .corner_uv);
  // The output mesh is the input's, positions and all.
  for (Vertex v : torus.vertices()) EXPECT_EQ(r.charts.mesh.position(v), torus.position(v));
  const atlas::Atlas packed = atlas::pack(cs.rectangles, o.pack);
  EXPECT_EQ(packed.width, r.atlas.width);
  EXPECT_EQ(packed.height, r.atlas.height);
}

TEST(MakeAtlas, ReportsEachStage) {
  std::vector<std::string> stages;
  AtlasOptions o = with_refine(kAutoRefineRatio);
  o.progress = [&](const std::string& s) { stages.push_back(s); };
  make_atlas(shapes::sphere(16, 8), o);
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.front(), "refining");
  EXPECT_EQ(stages.back(), "packing");
}

TEST(MakeAtlas, RejectsABadRefineRatio) {
  const Mesh m = shapes::cube(2);
  for (double bad : {-0.5, 101.0, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(make_atlas(m, with_refine(bad)), UsageError) << bad;
  test::expect_usage_error([&] { make_atlas(m, with_refine(-2.0)); },
                           "the refinement ratio -2 must be kAutoRefine or in [0, 100]");
}

}  // namespace
}  // namespace rectatlas
