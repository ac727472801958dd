// §5.4: the per-vertex stretch optimization.

#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

namespace rectatlas {
namespace {

struct Embedded {
  chart::ChartSet cs;  // optimization switched off: corner_uv is the relaxed embedding
};

Embedded embedded(const Mesh& mesh) {
  chart::ChartOptions o;
  o.optimization.sweeps = 0;
  return {chart::parameterize(mesh, cluster::cluster(mesh), o)};
}

TEST(ChartOptimize, LowersStretchKeepsInvariantsAndFlipsNothing) {
  Embedded e = embedded(shapes::make_shape(shapes::Shape::kCreature, 5000));
  chart::ChartSet& cs = e.cs;
  const param::StretchSummary before = chart::chart_stretch(cs);
  const chart::StretchOptimizationResult r =
      chart::optimize_stretch(cs.mesh, cs.clustering, cs.borders, cs.rectangles, cs.corner_uv);
  const param::StretchSummary after = chart::chart_stretch(cs);
  EXPECT_GT(r.moves, 0U);
  EXPECT_LT(r.energy_after, r.energy_before);
  EXPECT_GT(after.efficiency, before.efficiency);
  EXPECT_LT(after.max_linf, before.max_linf);
  EXPECT_EQ(after.flipped, 0U);
  // Border vertices slid in both charts by the same offset: invariant 3 still holds.
  EXPECT_EQ(chart::check_chart_set(cs), "");
}

TEST(ChartOptimize, FixedBorderLeavesTheBoundaryAlone) {
  Embedded e = embedded(shapes::make_shape(shapes::Shape::kTorus, 3000));
  chart::ChartSet& cs = e.cs;
  const auto original = cs.corner_uv;
  chart::StretchOptimizationOptions o;
  o.move_border = false;
  chart::optimize_stretch(cs.mesh, cs.clustering, cs.borders, cs.rectangles, cs.corner_uv, o);
  std::size_t moved_interior = 0;
  for (Face f : cs.mesh.faces())
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d& u = original[f.idx()][k];
      const chart::ChartRectangle& r = cs.rectangles[cs.clustering.face_cluster[f.idx()]];
      const bool on_side =
          u.x() == 0.0 || u.y() == 0.0 || u.x() == double(r.width) || u.y() == double(r.height);
      if (on_side)
        EXPECT_EQ(cs.corner_uv[f.idx()][k], u) << "face " << f.idx();
      else
        moved_interior += cs.corner_uv[f.idx()][k] != u ? 1 : 0;
    }
  EXPECT_GT(moved_interior, 0U);
  EXPECT_EQ(chart::check_chart_set(cs), "");
}

TEST(ChartOptimize, ZeroSweepsChangeNothingAndBadSizesThrow) {
  Embedded e = embedded(shapes::make_shape(shapes::Shape::kCreature, 2000));
  chart::ChartSet& cs = e.cs;
  const auto original = cs.corner_uv;
  chart::StretchOptimizationOptions o;
  o.sweeps = 0;
  const auto r =
      chart::optimize_stretch(cs.mesh, cs.clustering, cs.borders, cs.rectangles, cs.corner_uv, o);
  EXPECT_EQ(r.sweeps, 0);
  EXPECT_EQ(cs.corner_uv, original);
  auto shorter = cs.corner_uv;
  shorter.pop_back();
  EXPECT_THROW(chart::optimize_stretch(cs.mesh, cs.clustering, cs.borders, cs.rectangles, shorter),
               UsageError);
  o.sweeps = -1;
  EXPECT_THROW(
      chart::optimize_stretch(cs.mesh, cs.clustering, cs.borders, cs.rectangles, cs.corner_uv, o),
      UsageError);
}

}  // namespace
}  // namespace rectatlas
