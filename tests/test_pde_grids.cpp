// The texel layer (src/pde): topology, halo exchange, sync and the transfers, on built-in
// shapes with seams, T-junctions, extraordinary vertices and mesh boundaries, and on spot.

#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

AtlasResult atlas_of(const Mesh& mesh, int resolution) {
  AtlasOptions o;
  o.chart.resolution = resolution;
  return make_atlas(mesh, o);
}

struct Case {
  const char* name;
  Mesh (*make)();
  bool boundary;
};

Mesh cube_mesh() { return shapes::cube(6); }
Mesh cylinder_mesh() { return shapes::cylinder(48, 16, 1.0, 2.0); }
Mesh sphere_mesh() { return shapes::sphere(48, 24); }
Mesh torus_mesh() { return shapes::torus(48, 24, 1.0, 0.4); }

const Case kCases[] = {{"cube", cube_mesh, false},
                       {"cylinder", cylinder_mesh, true},
                       {"sphere", sphere_mesh, false},
                       {"torus", torus_mesh, false}};

class PdeGrids : public testing::TestWithParam<Case> {};

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST_P(PdeGrids, TopologyHaloAndSync) {
  const AtlasResult made = atlas_of(GetParam().make(), 256);
  pde::GridOptions go;
  go.halo = 2;
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas, go);
  const pde::TexelTopology& t = g.topology;
  EXPECT_EQ(pde::check_topology(t), "");
  EXPECT_EQ(g.halo.unresolved, 0u);
  // A surface of Euler characteristic χ ≠ 0 cut into rectangles must have extraordinary
  // vertices (Gauss–Bonnet, below); the open cylinder has them on its boundary.
  if (std::string(GetParam().name) != "torus") {
    EXPECT_GT(t.extraordinary, 0u);
  }
  EXPECT_EQ(t.boundary_extraordinary > 0, GetParam().boundary);
  int excess = 0;  // Σ (4 − valence) over interior stars is 4χ (discrete Gauss–Bonnet)
  for (const pde::CornerStar& s : t.stars)
    if (!s.boundary) excess += 4 - s.valence;
  const std::string name = GetParam().name;
  if (name == "cube" || name == "sphere") {
    EXPECT_EQ(excess, 8);
  }
  if (name == "torus") {
    EXPECT_EQ(excess, 0);
  }

  // A field holding each sample's id: after sync every copy holds its owner's value, and the
  // halo holds the value of the sample it copies, bit for bit.
  pde::ChartField<double> f(g.layout, 0.0);
  for (Index k = 0; k < t.num_charts(); ++k)
    for (std::int64_t j = 0; j <= g.layout->height[k]; ++j)
      for (std::int64_t i = 0; i <= g.layout->width[k]; ++i)
        f.at(k, i, j) = std::sin(static_cast<double>(t.local(k, i, j)));  // copies differ
  pde::sync(g.halo, f);
  pde::exchange(g.halo, f);
  for (std::size_t s = 0; s < f.values.size(); ++s) {
    const std::size_t id = g.halo.sample_of_slot[s];
    if (id != pde::kNoSample) {
      ASSERT_EQ(bits(f.values[s]), bits(f.values[g.halo.owner_slot[id]]));
    }
  }
  for (std::size_t n = 0; n < g.halo.copy_dst.size(); ++n)
    ASSERT_EQ(bits(f.values[g.halo.copy_dst[n]]), bits(f.values[g.halo.copy_src[n]]));

  // The halo is where the surface continues: a halo texel one step out from a side is about one
  // texel from the side's sample in 3D, as the core's own neighbours are.
  // Texel density may differ by ChartOptions::max_density_factor (3) between charts.
  constexpr double kMaxDensityFactor = 3.0;
  const double texel = 1.0 / made.charts.gamma;
  std::size_t checked = 0;
  for (Index k = 0; k < t.num_charts(); ++k) {
    const std::int64_t w = g.layout->width[k], h = g.layout->height[k];
    const auto near = [&](std::int64_t i, std::int64_t j, std::int64_t ci, std::int64_t cj) {
      const Vector3d& a = g.positions.at(k, i, j);
      if (!std::isfinite(a.x())) return;  // beyond the mesh boundary
      ++checked;
      EXPECT_LT((a - g.positions.at(k, ci, cj)).norm(), 4.0 * kMaxDensityFactor * texel)
          << GetParam().name << " chart " << k << " halo (" << i << ", " << j << ")";
    };
    for (std::int64_t i = 1; i < w; ++i) {
      near(i, -1, i, 0);
      near(i, h + 1, i, h);
    }
    for (std::int64_t j = 1; j < h; ++j) {
      near(-1, j, 0, j);
      near(w + 1, j, w, j);
    }
  }
  EXPECT_GT(checked, 100u);
}

TEST_P(PdeGrids, TangentVectorsTurnWithTheFrame) {
  const AtlasResult made = atlas_of(GetParam().make(), 256);
  pde::GridOptions go;
  go.halo = 2;
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas, go);
  // f = x + 2y + 3z sampled; its texel-frame differences are a tangent field. Exchanged as a
  // tangent field, each side halo vector must match the differences of the exchanged f there.
  std::vector<double> values;
  for (Vertex v : made.charts.mesh.vertices()) {
    const Vector3d& p = made.charts.mesh.position(v);
    values.push_back(p.x() + 2 * p.y() + 3 * p.z());
  }
  const pde::ChartField<double> f = pde::sample_vertex_field<double>(g, made.charts, values);
  pde::ChartField<Vector2d> d(g.layout, Vector2d::Zero());
  const pde::TexelTopology& t = g.topology;
  for (Index k = 0; k < t.num_charts(); ++k)
    for (std::int64_t j = 0; j <= g.layout->height[k]; ++j)
      for (std::int64_t i = 0; i <= g.layout->width[k]; ++i)
        d.at(k, i, j) =
            Vector2d(f.at(k, i + 1, j) - f.at(k, i - 1, j), f.at(k, i, j + 1) - f.at(k, i, j - 1)) *
            0.5;
  pde::sync(g.halo, d);
  pde::exchange(g.halo, d, true);
  double agree = 0.0;
  std::size_t n = 0;
  for (Index k = 0; k < t.num_charts(); ++k) {
    const std::int64_t w = g.layout->width[k];
    for (std::int64_t i = 2; i + 2 <= w; ++i) {
      const Vector2d local(f.at(k, i + 1, -1) - f.at(k, i - 1, -1), f.at(k, i, 0) - f.at(k, i, -2));
      const Vector2d& got = d.at(k, i, -1);
      if (!std::isfinite(got.x()) || local.norm() < 1e-9 || got.norm() < 1e-9) continue;
      agree += local.dot(got) / (local.norm() * got.norm());
      ++n;
    }
  }
  ASSERT_GT(n, 50u);
  EXPECT_GT(agree / static_cast<double>(n), 0.95) << "mean cosine over " << n << " halo vectors";
}

TEST_P(PdeGrids, VertexFieldsComeBack) {
  const AtlasResult made = atlas_of(GetParam().make(), 512);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  std::vector<double> values;
  for (Vertex v : made.charts.mesh.vertices()) {
    const Vector3d& p = made.charts.mesh.position(v);
    values.push_back(std::sin(2.0 * p.x()) + p.y() * p.z());
  }
  const pde::ChartField<double> f = pde::sample_vertex_field<double>(g, made.charts, values);
  const std::size_t n = made.mesh.num_vertices();
  const std::vector<double> back = pde::read_at_vertices(g, made.charts, f, n);
  double worst = 0.0;
  for (std::size_t v = 0; v < n; ++v) worst = std::max(worst, std::abs(back[v] - values[v]));
  // Linear in each face, read bilinearly from samples about a texel apart: off by at most the
  // field's change over a texel (|∇f| ≤ 3 here).
  EXPECT_LT(worst, 3.0 * 2.0 / made.charts.gamma) << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Shapes, PdeGrids, testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

template <class Fn>
void expect_usage_error_with(Fn&& fn, const std::string& part) {
  try {
    fn();
    ADD_FAILURE() << "no UsageError; expected one saying: " << part;
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PdeGrids, BadOptionsAndTablesAreRefused) {
  const AtlasResult made = atlas_of(shapes::cube(2), 64);
  pde::GridOptions go;
  go.halo = 5;
  expect_usage_error_with([&] { pde::make_chart_grids(made.charts, made.atlas, go); },
                          "halo 5 is not 1");
  chart::BorderTable table = chart::border_table(made.charts);
  table.pop_back();
  expect_usage_error_with([&] { pde::texel_topology(made.charts.rectangles, table); },
                          "border lists for");
  table = chart::border_table(made.charts);
  table[0][0].texels += 1000;
  expect_usage_error_with([&] { pde::texel_topology(made.charts.rectangles, table); },
                          "leaves its side");
}

}  // namespace
}  // namespace rectatlas
