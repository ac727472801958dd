// The intrinsic operators of src/pde against analytic answers: the Laplace–Beltrami operator
// of z on the unit sphere is −2z (z is an eigenfunction, eigenvalue −l(l+1) with l = 1); its
// error falls as the atlas resolution doubles. Diffusion conserves Σ M f; a run is bit-identical
// on 1 and 2 threads. Gradient and divergence on the sphere against ∇z and Δz.

#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector3d;

struct SphereError {
  double relative_l2 = 0.0;      //!< over the samples farther than kNear texels from every star
  double relative_l2_all = 0.0;  //!< over every sample
  double max_near = 0.0;         //!< largest |L z + 2z| / 2 within kNear texels of a star
  std::size_t samples = 0;
};

// Within this many texels (in any chart holding the star) of an extraordinary vertex.
constexpr std::int64_t kNear = 3;

// The unit sphere's chart grids, sphere(24, 12) at `resolution`, its samples projected onto the
// sphere (the mesh is a polyhedron: the errors would stop at its faceting otherwise).
pde::ChartGrids projected_sphere(int resolution) {
  AtlasOptions o;
  o.chart.resolution = resolution;
  const AtlasResult made = make_atlas(shapes::sphere(24, 12), o);
  pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  for (Vector3d& x : g.positions.values)
    if (std::isfinite(x.x())) x.normalize();
  return g;
}

// L z against −2z on the projected unit sphere.
SphereError sphere_laplacian_error(int resolution) {
  const pde::ChartGrids g = projected_sphere(resolution);
  const pde::SurfaceOperators ops = pde::surface_operators(g.topology, g.positions);
  const std::size_t n = ops.num_samples();
  Eigen::VectorXd z(static_cast<Eigen::Index>(n));
  for (std::size_t p = 0; p < n; ++p) {
    const auto [k, at] = g.topology.chart_texel(g.topology.owner[p]);
    z[static_cast<Eigen::Index>(p)] = g.positions.at(k, at[0], at[1]).z();
  }
  const Eigen::VectorXd lz = ops.laplacian(z);
  const pde::TexelTopology& t = g.topology;
  std::vector<char> near(n, 0);
  for (const pde::CornerStar& s : t.stars) {
    if (s.valence == 4) continue;
    for (const pde::StarEntry& c : s.charts) {
      const chart::ChartRectangle& r = t.rectangles[c.chart];
      for (std::int64_t j = std::max<std::int64_t>(0, c.at[1] - kNear);
           j <= std::min(r.height, c.at[1] + kNear); ++j)
        for (std::int64_t i = std::max<std::int64_t>(0, c.at[0] - kNear);
             i <= std::min(r.width, c.at[0] + kNear); ++i)
          near[t.sample_of_local[t.local(c.chart, i, j)]] = 1;
    }
  }
  SphereError out;
  out.samples = n;
  double err = 0.0, ref = 0.0, err_all = 0.0, ref_all = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const auto e = static_cast<Eigen::Index>(p);
    const double d = (lz[e] + 2.0 * z[e]) * (lz[e] + 2.0 * z[e]), r = 4.0 * z[e] * z[e];
    err_all += ops.mass[p] * d;
    ref_all += ops.mass[p] * r;
    if (near[p]) {
      out.max_near = std::max(out.max_near, std::sqrt(d) / 2.0);
    } else {
      err += ops.mass[p] * d;
      ref += ops.mass[p] * r;
    }
  }
  out.relative_l2 = std::sqrt(err / ref);
  out.relative_l2_all = std::sqrt(err_all / ref_all);
  return out;
}

TEST(PdeOperators, LaplaceBeltramiOfZOnTheSphere) {
  const int lo = RECTATLAS_TEST_ASAN ? 64 : 128;
  const SphereError coarse = sphere_laplacian_error(lo);
  const SphereError fine = sphere_laplacian_error(2 * lo);
  for (const auto& [r, e] : {std::pair{lo, coarse}, std::pair{2 * lo, fine}})
    std::printf(
        "sphere L z = -2z at %4d: relative L2 %.4g away from extraordinary vertices, %.4g "
        "over all %zu samples, largest near them %.3g\n",
        r, e.relative_l2, e.relative_l2_all, e.samples, e.max_near);
  // Measured: over all samples 0.107 at 64, 0.095 at 128, 0.075 at 256 texels (1.79 at 128 and
  // 2.38 at 256 when every cell took the mean of its two splittings); away from the stars 0.011.
  // What is left is where the parametrization is sheared hard (docs/pde.md, "Accuracy").
  EXPECT_LT(coarse.relative_l2, 0.02);
  EXPECT_LT(coarse.relative_l2_all, 0.12);
  EXPECT_LT(fine.relative_l2_all, coarse.relative_l2_all);
  EXPECT_LT(fine.max_near, 10.0);
}

// In the bulk of the sphere's samples L z is −2z to within a few percent: the median and
// quartiles of L z / z over the samples with |z| > 0.3.
TEST(PdeOperators, LaplaceBeltramiOfZIsRightInTheBulk) {
  const pde::ChartGrids g = projected_sphere(256);
  const pde::SurfaceOperators ops = pde::surface_operators(g.topology, g.positions);
  Eigen::VectorXd z(static_cast<Eigen::Index>(ops.num_samples()));
  for (std::size_t p = 0; p < ops.num_samples(); ++p) {
    const auto [k, at] = g.topology.chart_texel(g.topology.owner[p]);
    z[static_cast<Eigen::Index>(p)] = g.positions.at(k, at[0], at[1]).z();
  }
  const Eigen::VectorXd lz = ops.laplacian(z);
  std::vector<double> ratio;
  for (Eigen::Index p = 0; p < z.size(); ++p)
    if (std::abs(z[p]) > 0.3) ratio.push_back(lz[p] / z[p]);
  std::sort(ratio.begin(), ratio.end());
  const auto at = [&](double q) { return ratio[static_cast<std::size_t>(q * (ratio.size() - 1))]; };
  std::printf("L z / z quartiles %.4f %.4f %.4f (want -2)\n", at(0.25), at(0.5), at(0.75));
  EXPECT_NEAR(at(0.5), -2.0, 0.02);
  EXPECT_NEAR(at(0.25), -2.0, 0.1);
  EXPECT_NEAR(at(0.75), -2.0, 0.1);
  EXPECT_NEAR(ops.area, 4.0 * 3.141592653589793, 0.01);
}

TEST(PdeOperators, StiffnessIsSymmetricWithZeroRowSums) {
  AtlasOptions o;
  o.chart.resolution = 256;
  const AtlasResult made = make_atlas(shapes::cylinder(32, 8, 1.0, 1.0), o);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  const pde::SurfaceOperators& ops = g.operators;
  const Eigen::SparseMatrix<double> k = ops.stiffness_matrix();
  const Eigen::SparseMatrix<double> kt = k.transpose();
  EXPECT_LT((k - kt).norm(), 1e-12 * k.norm());
  for (std::size_t p = 0; p < ops.num_samples(); ++p) {
    double sum = 0.0, diag = 0.0;
    for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e) {
      sum += ops.stiffness[e];
      if (ops.column[e] == p) diag = ops.stiffness[e];
    }
    ASSERT_LT(std::abs(sum), 1e-9 * std::max(1.0, diag)) << "row " << p;
    ASSERT_GE(diag, 0.0);
  }
  // The lateral area of the cylinder's polyhedron (32 flat sides of a radius-1 circle, height 1).
  const double area = 32.0 * 2.0 * std::sin(3.141592653589793 / 32.0);
  // The cells straddling the facets' edges are not planar: their area is off by about 1e-4.
  EXPECT_NEAR(ops.area, area, 1e-3 * area);
}

// Explicit diffusion steps through the stencil and the halo, as reaction–diffusion takes them.
pde::ChartField<double> diffuse(const AtlasResult& made, int threads, int steps,
                                std::vector<double>* totals) {
  pde::GridOptions go;
  go.threads = threads;
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas, go);
  const auto stencil = pde::laplace_stencil<double>(g.topology, g.halo, g.operators);
  std::vector<double> values;
  for (Vertex v : made.charts.mesh.vertices())
    values.push_back(made.charts.mesh.position(v).x() > 0.0 ? 1.0 : 0.0);
  pde::ChartField<double> f = pde::sample_vertex_field<double>(g, made.charts, values);
  pde::ChartField<double> lf(g.layout, 0.0);
  const double dt = 0.9 * 2.0 / g.operators.max_rate;
  const auto total = [&] {
    double s = 0.0;
    for (std::size_t p = 0; p < g.topology.num_samples(); ++p)
      s += g.operators.mass[p] * f.values[g.halo.owner_slot[p]];
    return s;
  };
  if (totals) totals->push_back(total());
  mesh::in_arena(threads, [&] {
    for (int n = 0; n < steps; ++n) {
      pde::apply_laplacian(stencil, g.halo, g.operators, f, lf);
      for (std::size_t s = 0; s < f.values.size(); ++s)
        if (g.halo.sample_of_slot[s] != pde::kNoSample) f.values[s] += dt * lf.values[s];
      pde::exchange(g.halo, f);
      if (totals) totals->push_back(total());
    }
  });
  return f;
}

double spread(const AtlasResult& made, const pde::ChartField<double>& f) {
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  double mean = 0.0;
  for (std::size_t p = 0; p < g.topology.num_samples(); ++p)
    mean += g.operators.mass[p] * f.values[g.halo.owner_slot[p]];
  mean /= g.operators.area;
  double s = 0.0;
  for (std::size_t p = 0; p < g.topology.num_samples(); ++p)
    s += g.operators.mass[p] * std::pow(f.values[g.halo.owner_slot[p]] - mean, 2);
  return std::sqrt(s / g.operators.area);
}

TEST(PdeOperators, DiffusionConservesTheIntegralAndIsThreadIndependent) {
  AtlasOptions o;
  o.chart.resolution = 64;
  const AtlasResult made = make_atlas(shapes::cube(4), o);
  std::vector<double> totals;
  const pde::ChartField<double> one = diffuse(made, 1, 200, &totals);
  for (std::size_t n = 1; n < totals.size(); ++n)
    EXPECT_NEAR(totals[n], totals[n - 1], 1e-9 * std::abs(totals[0])) << "step " << n;
  const pde::ChartField<double> two = diffuse(made, 2, 200, nullptr);
  ASSERT_EQ(one.values.size(), two.values.size());
  EXPECT_EQ(std::memcmp(one.values.data(), two.values.data(), one.values.size() * sizeof(double)),
            0);
  // Diffusion smooths: the field's spread (its L2 distance from its mean) falls.
  EXPECT_LT(spread(made, one), 0.97 * spread(made, diffuse(made, 1, 0, nullptr)));
}

// Gradient and divergence by central differences with the per-sample metric, on the unit sphere
// (samples projected onto it): ∇z is e_z's tangential part, div ∇z = Δz = −2z. The quantiles of
// the pointwise errors over the samples (the sheared cells near a few stars hold the largest
// ones, as for L) fall as the texels shrink: measured medians 5.5e-4 and 1.5e-4 for the
// gradient, 4.7e-3 and 3.0e-3 for the divergence at 128 and 256.
struct DifferentialError {
  double gradient_median = 0.0, gradient_p90 = 0.0, divergence_median = 0.0;
};

DifferentialError sphere_differential_error(int resolution) {
  const pde::ChartGrids g = projected_sphere(resolution);
  const pde::SampleMetric metric = pde::sample_metric(g.positions);
  pde::ChartField<double> z(g.layout, 0.0);
  for (std::size_t s = 0; s < z.values.size(); ++s) z.values[s] = g.positions.values[s].z();
  const pde::ChartField<Eigen::Vector2d> grad = pde::gradient(metric, z);
  const pde::ChartField<double> div = pde::divergence(metric, g.halo, grad);
  std::vector<double> eg, ed;
  const pde::GridLayout& l = *g.layout;
  for (Index k = 0; k < l.num_charts(); ++k)
    for (std::int64_t j = 1; j < l.height[k]; ++j)
      for (std::int64_t i = 1; i < l.width[k]; ++i) {
        const std::size_t s = l.index(k, i, j);
        const Vector3d x = g.positions.values[s];
        const Vector3d xu = 0.5 * (g.positions.at(k, i + 1, j) - g.positions.at(k, i - 1, j));
        const Vector3d xv = 0.5 * (g.positions.at(k, i, j + 1) - g.positions.at(k, i, j - 1));
        const Vector3d got = grad.values[s].x() * xu + grad.values[s].y() * xv;
        const Vector3d want = Vector3d::UnitZ() - x.z() * x;
        eg.push_back((got - want).norm());
        ed.push_back(std::abs(div.values[s] + 2.0 * x.z()) / 2.0);
      }
  const auto quantile = [](std::vector<double> v, double q) {
    const auto at = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + at, v.end());
    return v[static_cast<std::size_t>(at)];
  };
  return {quantile(eg, 0.5), quantile(eg, 0.9), quantile(ed, 0.5)};
}

TEST(PdeOperators, GradientAndDivergenceOnTheSphere) {
  const int lo = RECTATLAS_TEST_ASAN ? 64 : 128;
  const DifferentialError coarse = sphere_differential_error(lo);
  const DifferentialError fine = sphere_differential_error(2 * lo);
  for (const auto& [r, e] : {std::pair{lo, coarse}, std::pair{2 * lo, fine}})
    std::printf(
        "sphere at %4d: |grad z - e_z tangential| median %.3g, 90%% %.3g; |div grad z + 2z|/2 "
        "median %.3g\n",
        r, e.gradient_median, e.gradient_p90, e.divergence_median);
  EXPECT_LT(coarse.gradient_median, 0.005);
  EXPECT_LT(fine.gradient_median, coarse.gradient_median);
  EXPECT_LT(fine.gradient_p90, coarse.gradient_p90);
  EXPECT_LT(coarse.divergence_median, 0.02);
  EXPECT_LT(fine.divergence_median, coarse.divergence_median);
}

}  // namespace
}  // namespace rectatlas
