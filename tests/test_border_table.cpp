// The border table (chart_border_table.h), rebuilt independently from the output mesh: every
// chart-boundary edge, seen from both charts through corner_uv alone, must lie in a run of the
// table that maps its ends onto the other chart's coordinates of the same vertices.

#include <rectatlas/chart/border_table.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <map>
#include <string>

#include "helpers.h"

namespace rectatlas {
namespace {

using chart::BorderRun;
using chart::Side;

chart::ChartSet charts_of(const Mesh& mesh, int resolution, double chart_size = 0.09) {
  chart::ChartOptions o;
  o.resolution = resolution;
  cluster::ClusterOptions co;
  co.max_chart_radius = chart_size;
  return chart::parameterize(mesh, cluster::cluster(mesh, co), o);
}

// The sides of a w × h rectangle that texel point t lies on (bit k for side k).
unsigned sides_of(const Eigen::Vector2d& t, const chart::ChartRectangle& r) {
  const double tol = 1e-9 * static_cast<double>(std::max(r.width, r.height));
  unsigned s = 0;
  if (std::abs(t.y()) <= tol) s |= 1U << 0;
  if (std::abs(t.x() - static_cast<double>(r.width)) <= tol) s |= 1U << 1;
  if (std::abs(t.y() - static_cast<double>(r.height)) <= tol) s |= 1U << 2;
  if (std::abs(t.x()) <= tol) s |= 1U << 3;
  return s;
}

double along(Side s, const Eigen::Vector2d& t) {
  return s == Side::kBottom || s == Side::kTop ? t.x() : t.y();
}

// One chart's view of a boundary edge: its chart and the texel coordinates of its two ends,
// ordered by mesh vertex index.
struct EdgeSide {
  Index chart;
  Eigen::Vector2d a, b;
};

const BorderRun* run_at(const std::vector<BorderRun>& runs, Side side, double mid) {
  for (const BorderRun& r : runs)
    if (r.side == side && static_cast<double>(r.begin) < mid &&
        mid < static_cast<double>(r.begin + r.texels))
      return &r;
  return nullptr;
}

// Returns the number of edges checked; every failure is an EXPECT.
std::size_t check_table(const chart::ChartSet& cs, const chart::BorderTable& table) {
  const Mesh& m = cs.mesh;
  EXPECT_EQ(table.size(), cs.rectangles.size());
  // Runs tile every side exactly, and shared runs agree with their mirror in the neighbour.
  for (Index k = 0; k < table.size(); ++k) {
    const chart::ChartRectangle& r = cs.rectangles[k];
    std::int64_t next[4] = {0, 0, 0, 0};
    for (const BorderRun& run : table[k]) {
      const int s = static_cast<int>(run.side);
      EXPECT_EQ(run.begin, next[s]) << "chart " << k << " side " << chart::side_name(run.side);
      EXPECT_GT(run.texels, 0);
      next[s] = run.begin + run.texels;
      if (run.neighbour == kInvalidIndex) continue;
      int mirrors = 0;
      for (const BorderRun& o : table[run.neighbour])
        mirrors += o.segment == run.segment && o.neighbour == k && o.side == run.neighbour_side &&
                   o.begin == run.neighbour_begin && o.neighbour_begin == run.begin &&
                   o.reversed == run.reversed && o.texels == run.texels;
      EXPECT_GE(mirrors, 1) << "chart " << k << "'s run of segment " << run.segment;
    }
    EXPECT_EQ(next[0], r.width);
    EXPECT_EQ(next[1], r.height);
    EXPECT_EQ(next[2], r.width);
    EXPECT_EQ(next[3], r.height);
  }

  // Chart-boundary edges from the mesh: edges whose sides differ in chart or in texel coordinates.
  std::map<std::pair<Index, Index>, std::vector<EdgeSide>> edges;
  for (Face f : m.faces()) {
    const auto vs = m.vertices(f);
    const Index k = cs.clustering.face_cluster[f.idx()];
    for (int c = 0; c < 3; ++c) {
      Index u = vs[c].idx(), v = vs[(c + 1) % 3].idx();
      Eigen::Vector2d tu = cs.corner_uv[f.idx()][c], tv = cs.corner_uv[f.idx()][(c + 1) % 3];
      if (u > v) {
        std::swap(u, v);
        std::swap(tu, tv);
      }
      edges[{u, v}].push_back({k, tu, tv});
    }
  }
  std::map<const BorderRun*, double> covered;
  std::size_t checked = 0;
  for (const auto& [e, sides] : edges) {
    const bool interior = sides.size() == 2 && sides[0].chart == sides[1].chart &&
                          (sides[0].a - sides[1].a).norm() < 1e-9 &&
                          (sides[0].b - sides[1].b).norm() < 1e-9;
    if (interior) continue;
    for (std::size_t s = 0; s < sides.size(); ++s) {
      const EdgeSide& me = sides[s];
      const chart::ChartRectangle& r = cs.rectangles[me.chart];
      const unsigned common = sides_of(me.a, r) & sides_of(me.b, r);
      if (common == 0) {
        ADD_FAILURE() << "edge " << e.first << "-" << e.second << " of chart " << me.chart
                      << " is not along a side";
        continue;
      }
      const Side side = static_cast<Side>(std::countr_zero(common));
      const double a = along(side, me.a), b = along(side, me.b);
      const BorderRun* run = run_at(table[me.chart], side, 0.5 * (a + b));
      if (run == nullptr) {
        ADD_FAILURE() << "no run of chart " << me.chart << " holds edge " << e.first << "-"
                      << e.second;
        continue;
      }
      covered[run] += std::abs(b - a);
      ++checked;
      if (sides.size() == 1) {
        EXPECT_EQ(run->neighbour, kInvalidIndex) << "a mesh-boundary edge in a shared run";
        continue;
      }
      const EdgeSide& other = sides[1 - s];
      EXPECT_EQ(run->neighbour, other.chart);
      const chart::ChartRectangle& ro = cs.rectangles[other.chart];
      const auto map = [&](double t) {
        const double d = t - static_cast<double>(run->begin);
        return static_cast<double>(run->neighbour_begin) +
               (run->reversed ? static_cast<double>(run->texels) - d : d);
      };
      // Both ends of the edge, mapped through the run, land on the other chart's same vertices.
      EXPECT_NEAR(map(a), along(run->neighbour_side, other.a), 1e-6);
      EXPECT_NEAR(map(b), along(run->neighbour_side, other.b), 1e-6);
      EXPECT_NE(sides_of(other.a, ro) & sides_of(other.b, ro) &
                    (1U << static_cast<unsigned>(run->neighbour_side)),
                0U)
          << "the neighbour's side is not where the edge lies";
    }
  }
  // Every run is covered by its edges, end to end.
  for (Index k = 0; k < table.size(); ++k)
    for (const BorderRun& run : table[k])
      EXPECT_NEAR(covered[&run], static_cast<double>(run.texels), 1e-6)
          << "chart " << k << " segment " << run.segment;
  return checked;
}

TEST(BorderTable, CubeSidesMeetTheirNeighbours) {
  chart::ChartOptions o;
  o.texels_per_unit = 8.0;
  cluster::ClusterOptions co;
  co.max_chart_radius = 0.0;
  const Mesh cube = shapes::cube(8);
  const chart::ChartSet cs = chart::parameterize(cube, cluster::cluster(cube, co), o);
  ASSERT_EQ(cs.rectangles.size(), 6U);
  const chart::BorderTable table = chart::border_table(cs);
  for (Index k = 0; k < 6; ++k) {
    ASSERT_EQ(table[k].size(), 4U) << "a cube face meets one neighbour per side";
    for (const BorderRun& run : table[k]) {
      EXPECT_EQ(run.begin, 0);
      EXPECT_EQ(run.texels, 16);
      EXPECT_NE(run.neighbour, kInvalidIndex);
      EXPECT_NE(run.neighbour, k);
    }
  }
  EXPECT_EQ(check_table(cs, table), 6U * 4U * 8U) << "each side of 8 edges seen once per chart";
}

TEST(BorderTable, OpenGridHasOnlyBoundaryRuns) {
  const chart::ChartSet cs = charts_of(shapes::grid(30, 20, 3.0, 2.0), 64, 0.0);
  const chart::BorderTable table = chart::border_table(cs);
  ASSERT_EQ(table.size(), 1U);
  for (const BorderRun& run : table[0]) EXPECT_EQ(run.neighbour, kInvalidIndex);
  EXPECT_GT(check_table(cs, table), 0U);
}

class BorderTableShapes : public testing::TestWithParam<shapes::Shape> {};

TEST_P(BorderTableShapes, RebuiltFromTheMesh) {
  const chart::ChartSet cs = charts_of(shapes::make_shape(GetParam(), 8000), 256);
  const chart::BorderTable table = chart::border_table(cs);
  EXPECT_GT(check_table(cs, table), cs.rectangles.size() * 4);
}

INSTANTIATE_TEST_SUITE_P(Builtin, BorderTableShapes, testing::ValuesIn(shapes::all_shapes()),
                         [](const auto& info) {
                           return std::string(shapes::shape_name(info.param));
                         });

TEST(BorderTable, SmallShapes) {
  for (const Mesh& m : {shapes::tetrahedron(), shapes::single_triangle(), shapes::torus(12, 8),
                        shapes::cylinder(12, 6)}) {
    const chart::ChartSet cs = charts_of(m, 64);
    EXPECT_GT(check_table(cs, chart::border_table(cs)), 0U);
  }
}

// Shared meshes: a self-bordering, T-junction-rich real case (skipped under ASan for time).
TEST(BorderTable, SharedMeshes) {
  if (RECTATLAS_TEST_ASAN) GTEST_SKIP() << "Release only: large meshes";
  for (const char* name : {"fandisk.obj", "spot.obj"}) {
    const Mesh m = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + name).mesh;
    const chart::ChartSet cs = charts_of(m, 512);
    EXPECT_GT(check_table(cs, chart::border_table(cs)), cs.rectangles.size() * 4) << name;
  }
}

}  // namespace
}  // namespace rectatlas
