// The multigrid-preconditioned Poisson solver of src/pde against Eigen's SimplicialLDLT on the
// same matrix: closed shapes (α = 0, singular: the per-component mean fixed), a shape with a
// boundary and a definite backward-Euler matrix (α > 0), two components at once. The iteration
// count does not grow with the resolution; a warm start at the solution stops at once; results
// are bit-identical on 1 and 2 threads.

#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/poisson.h>
#include <rectatlas/pde/solver.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>

#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector3d;

pde::ChartGrids grids_of(const Mesh& mesh, int resolution) {
  AtlasOptions o;
  o.chart.resolution = resolution;
  const AtlasResult made = make_atlas(mesh, o);
  return pde::make_chart_grids(made.charts, made.atlas);
}

// Two spheres apart, one mesh.
Mesh two_spheres() {
  const Mesh a = shapes::sphere(16, 8);
  std::vector<Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;
  for (int copy = 0; copy < 2; ++copy) {
    const auto base = static_cast<Index>(positions.size());
    for (const Vector3d& x : a.positions()) positions.push_back(x + Vector3d(3.0 * copy, 0, 0));
    for (const Face f : a.faces()) {
      const Halfedge h = a.halfedge(f);
      triangles.push_back({base + a.to_vertex(h).idx(), base + a.to_vertex(a.next(h)).idx(),
                           base + a.to_vertex(a.next(a.next(h))).idx()});
    }
  }
  return Mesh::from_triangles(std::move(positions), triangles);
}

// b_p = M_p f(x_p) for a smooth f that is not a constant on any component.
std::vector<double> load(const pde::ChartGrids& g, double phase = 0.0) {
  const std::size_t n = g.topology.num_samples();
  std::vector<double> b(n);
  for (std::size_t p = 0; p < n; ++p) {
    const auto [k, at] = g.topology.chart_texel(g.topology.owner[p]);
    const Vector3d x = g.positions.at(k, at[0], at[1]);
    b[p] = g.operators.mass[p] * (x.z() + 0.5 * x.x() * x.y() + std::sin(3.0 * x.x() + phase));
  }
  return b;
}

// The exact answer by sparse LDLᵀ: α > 0, A = α M + K; α = 0, K with one sample of each
// component pinned and b's component means removed, then the solution's means removed. Samples
// with a zero row get 0.
std::vector<double> reference(const pde::ChartGrids& g, const pde::PoissonSolver& solver,
                              std::vector<double> b, double alpha,
                              const std::vector<int>& component) {
  const pde::SurfaceOperators& ops = g.operators;
  const std::size_t n = ops.num_samples();
  const std::size_t nc = solver.num_components();
  std::vector<double> sum(nc, 0.0), count(nc, 0.0);
  for (std::size_t p = 0; p < n; ++p)
    if (component[p] >= 0) {
      sum[component[p]] += b[p];
      count[component[p]] += 1.0;
    }
  std::vector<char> pinned(n, 0);
  std::vector<char> seen(nc, 0);
  for (std::size_t p = 0; p < n; ++p) {
    if (component[p] < 0) {
      pinned[p] = 1;
    } else if (alpha == 0.0 && !seen[component[p]]) {
      seen[component[p]] = 1;
      pinned[p] = 1;
    }
    if (component[p] >= 0 && alpha == 0.0) b[p] -= sum[component[p]] / count[component[p]];
  }
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  for (std::size_t p = 0; p < n; ++p) {
    const auto i = static_cast<Eigen::Index>(p);
    rhs[i] = pinned[p] ? 0.0 : b[p];
    if (pinned[p]) t.emplace_back(i, i, 1.0);
    if (pinned[p]) continue;
    for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e) {
      const std::size_t q = ops.column[e];
      if (pinned[q]) continue;
      t.emplace_back(i, static_cast<Eigen::Index>(q),
                     ops.stiffness[e] + (q == p ? alpha * ops.mass[p] : 0.0));
    }
  }
  Eigen::SparseMatrix<double> a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  a.setFromTriplets(t.begin(), t.end());
  const pde::PositiveDefiniteSolver direct(a);
  const Eigen::VectorXd x = direct.solve(rhs);
  std::vector<double> out(x.data(), x.data() + n);
  return out;
}

// Per-sample component from a probe solve: the solver's own numbering is private, so the test
// finds the components from K's graph.
std::vector<int> components(const pde::SurfaceOperators& ops) {
  const std::size_t n = ops.num_samples();
  std::vector<int> id(n, -1);
  int next = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const auto diag = [&](std::size_t p) {
      for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e)
        if (ops.column[e] == p) return ops.stiffness[e];
      return 0.0;
    };
    if (id[s] >= 0 || !(diag(s) > 0.0)) continue;
    std::vector<std::size_t> stack{s};
    id[s] = next;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e) {
        const std::size_t q = ops.column[e];
        if (id[q] < 0 && ops.stiffness[e] != 0.0 && diag(q) > 0.0) {
          id[q] = next;
          stack.push_back(q);
        }
      }
    }
    ++next;
  }
  return id;
}

// max |x − y| / max |y| after removing each one's per-component mean (α = 0: constants are free).
double relative_difference(std::vector<double> x, std::vector<double> y,
                           const std::vector<int>& component, bool remove_means) {
  const int nc = 1 + *std::max_element(component.begin(), component.end());
  for (std::vector<double>* v : {&x, &y}) {
    std::vector<double> sum(static_cast<std::size_t>(nc), 0.0), count(sum);
    for (std::size_t p = 0; p < v->size(); ++p)
      if (component[p] >= 0) {
        sum[component[p]] += (*v)[p];
        count[component[p]] += 1.0;
      }
    for (std::size_t p = 0; p < v->size(); ++p)
      if (component[p] >= 0 && remove_means) (*v)[p] -= sum[component[p]] / count[component[p]];
  }
  double diff = 0.0, scale = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p) {
    diff = std::max(diff, std::abs(x[p] - y[p]));
    scale = std::max(scale, std::abs(y[p]));
  }
  return diff / scale;
}

struct Case {
  pde::PoissonStats stats;
  double difference = 0.0;
  std::size_t levels = 0, samples = 0;
};

Case solve_against_reference(const Mesh& mesh, int resolution, double alpha) {
  const pde::ChartGrids g = grids_of(mesh, resolution);
  pde::PoissonOptions o;
  o.mass_weight = alpha;
  o.tolerance = 1e-12;
  o.coarsest_size = 200;
  const pde::PoissonSolver solver(g.topology, g.operators, o);
  const std::vector<double> b = load(g);
  std::vector<double> x(b.size(), 0.0);
  Case c;
  c.stats = solver.solve(b, x);
  const std::vector<int> comp = components(g.operators);
  c.difference = relative_difference(x, reference(g, solver, b, alpha, comp), comp, alpha == 0.0);
  c.levels = solver.num_levels();
  c.samples = b.size();
  return c;
}

TEST(PdePoisson, ClosedShapeMatchesDirectSolve) {
  const Case c = solve_against_reference(shapes::torus(24, 12), 96, 0.0);
  EXPECT_TRUE(c.stats.converged);
  EXPECT_GE(c.levels, 3u);
  EXPECT_LT(c.stats.residual, 1e-12);
  EXPECT_LT(c.difference, 1e-8) << c.samples << " samples";
  EXPECT_LE(c.stats.iterations, 40);
}

TEST(PdePoisson, BoundaryShapeMatchesDirectSolve) {
  for (const double alpha : {0.0, 50.0}) {
    const Case c =
        solve_against_reference(shapes::make_shape(shapes::Shape::kTerrain, 2000), 96, alpha);
    EXPECT_TRUE(c.stats.converged) << "alpha " << alpha;
    EXPECT_GE(c.levels, 3u);
    EXPECT_LT(c.difference, 1e-8) << "alpha " << alpha << ", " << c.samples << " samples";
  }
}

TEST(PdePoisson, TwoComponents) {
  const pde::ChartGrids g = grids_of(two_spheres(), 64);
  const pde::PoissonSolver solver(g.topology, g.operators);
  EXPECT_EQ(solver.num_components(), 2u);
  const Case c = solve_against_reference(two_spheres(), 64, 0.0);
  EXPECT_TRUE(c.stats.converged);
  EXPECT_LT(c.difference, 1e-8);
}

// Multigrid's point: the iterations to a fixed tolerance do not grow with the samples.
TEST(PdePoisson, IterationsIndependentOfResolution) {
  const Mesh mesh = shapes::sphere(24, 12);
  std::array<int, 2> iterations{};
  std::array<std::size_t, 2> samples{};
  const int base = RECTATLAS_TEST_ASAN ? 48 : 96;
  for (int r = 0; r < 2; ++r) {
    const pde::ChartGrids g = grids_of(mesh, base << r);
    pde::PoissonOptions o;
    o.tolerance = 1e-8;
    o.coarsest_size = 200;
    const pde::PoissonSolver solver(g.topology, g.operators, o);
    const std::vector<double> b = load(g);
    std::vector<double> x(b.size(), 0.0);
    const pde::PoissonStats s = solver.solve(b, x);
    EXPECT_TRUE(s.converged);
    iterations[r] = s.iterations;
    samples[r] = b.size();
  }
  EXPECT_GT(samples[1], 3 * samples[0]);
  EXPECT_LE(iterations[0], 25);
  EXPECT_LE(iterations[1], iterations[0] + 3) << samples[0] << " and " << samples[1] << " samples";
}

TEST(PdePoisson, WarmStartAtSolutionStops) {
  const pde::ChartGrids g = grids_of(shapes::sphere(24, 12), 64);
  pde::PoissonOptions o;
  o.tolerance = 1e-6;
  const pde::PoissonSolver solver(g.topology, g.operators, o);
  const std::vector<double> b = load(g);
  std::vector<double> x(b.size(), 0.0);
  const pde::PoissonStats cold = solver.solve(b, x);
  EXPECT_TRUE(cold.converged);
  EXPECT_GE(cold.iterations, 3);
  // A constant shift is in the null space: still the solution.
  for (double& v : x) v += 2.0;
  const pde::PoissonStats warm = solver.solve(b, x);
  EXPECT_LE(warm.iterations, 1);
  EXPECT_LE(warm.initial_residual, 1e-6);
  EXPECT_TRUE(warm.converged);
}

TEST(PdePoisson, BitIdenticalOnOneAndTwoThreads) {
  const pde::ChartGrids g = grids_of(shapes::sphere(24, 12), RECTATLAS_TEST_ASAN ? 64 : 128);
  for (const double alpha : {0.0, 10.0}) {
    pde::PoissonOptions o;
    o.mass_weight = alpha;
    o.tolerance = 1e-9;
    std::array<std::vector<double>, 2> x;
    std::array<pde::PoissonStats, 2> s;
    for (int t = 0; t < 2; ++t) {
      tbb::task_arena arena(t + 1);
      arena.execute([&] {
        const pde::PoissonSolver solver(g.topology, g.operators, o);
        const std::vector<double> b = load(g);
        x[t].assign(b.size(), 0.0);
        s[t] = solver.solve(b, x[t]);
      });
    }
    EXPECT_EQ(s[0].iterations, s[1].iterations);
    EXPECT_EQ(s[0].residual, s[1].residual);
    ASSERT_EQ(x[0].size(), x[1].size());
    EXPECT_EQ(std::memcmp(x[0].data(), x[1].data(), x[0].size() * sizeof(double)), 0)
        << "alpha " << alpha;
  }
}

TEST(PdePoisson, WrongSizes) {
  const pde::ChartGrids g = grids_of(shapes::sphere(12, 6), 32);
  const pde::PoissonSolver solver(g.topology, g.operators);
  const std::size_t n = g.topology.num_samples();
  std::vector<double> b(n + 1, 1.0), x(n, 0.0);
  test::expect_usage_error([&] { solver.solve(b, x); }, "poisson: b has " + std::to_string(n + 1) +
                                                            " entries and x " + std::to_string(n) +
                                                            ", the solver has " +
                                                            std::to_string(n) + " samples");
  pde::PoissonOptions o;
  o.mass_weight = -1.0;
  test::expect_usage_error([&] { pde::PoissonSolver(g.topology, g.operators, o); },
                           "poisson: mass_weight -1 is not a finite α >= 0");
}

// b = 0 (or a constant, all outside K's range): x = 0 at once.
TEST(PdePoisson, RightHandSideOutsideRange) {
  const pde::ChartGrids g = grids_of(shapes::sphere(12, 6), 32);
  const pde::PoissonSolver solver(g.topology, g.operators);
  std::vector<double> b(g.topology.num_samples(), 3.0), x(b.size(), 1.0);
  const pde::PoissonStats s = solver.solve(b, x);
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(*std::max_element(x.begin(), x.end()), 0.0);
}

}  // namespace
}  // namespace rectatlas
