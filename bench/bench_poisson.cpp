// The multigrid-preconditioned Poisson solver (include/rectatlas/pde/poisson.h) on the bunny's
// atlas: setup, a solve to relative residual 1e-4 from zero, and one warm-started from the
// solution of a slightly different right-hand side (a fluid step's pressure from the last one),
// α = 0 (the pressure projection). Each at 1 and 2 threads, one task arena for the whole run.
// Mesh: stanford-bunny; args (resolution, threads): --resolution 512 gives about 206K samples,
// 1024 about 0.8M, 2048 about 3.2M.
//   build/release/bench/bench_poisson [--benchmark_filter=...]

#include <rectatlas/io/read.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/poisson.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

namespace {

using namespace rectatlas;

// The bunny's chart grids at one resolution, made once per process.
const pde::ChartGrids& bunny(int resolution) {
  static std::map<int, std::unique_ptr<pde::ChartGrids>> made;
  auto& g = made[resolution];
  if (!g) {
    const Mesh mesh =
        io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/stanford-bunny.obj").mesh;
    AtlasOptions o;
    o.chart.resolution = resolution;
    const AtlasResult atlas = make_atlas(mesh, o);
    g = std::make_unique<pde::ChartGrids>(pde::make_chart_grids(atlas.charts, atlas.atlas));
  }
  return *g;
}

// b_p = M_p f(x_p), f smooth at the scale of the bunny's ears; `phase` shifts it a little.
std::vector<double> load(const pde::ChartGrids& g, double phase) {
  const std::size_t n = g.topology.num_samples();
  std::vector<double> b(n);
  for (std::size_t p = 0; p < n; ++p) {
    const auto [k, at] = g.topology.chart_texel(g.topology.owner[p]);
    const Eigen::Vector3d x = g.positions.at(k, at[0], at[1]) * 40.0;
    b[p] = g.operators.mass[p] *
           (std::sin(x.x() + phase) * std::cos(0.7 * x.y()) + std::sin(1.3 * x.z() - phase));
  }
  return b;
}

void BM_PoissonSetup(benchmark::State& state) {
  const pde::ChartGrids& g = bunny(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  std::size_t levels = 0;
  double complexity = 0.0;
  arena.execute([&] {
    for (auto _ : state) {
      const pde::PoissonSolver solver(g.topology, g.operators);
      levels = solver.num_levels();
      complexity = solver.operator_complexity();
      benchmark::DoNotOptimize(levels);
    }
  });
  state.counters["samples"] = static_cast<double>(g.topology.num_samples());
  state.counters["levels"] = static_cast<double>(levels);
  state.counters["op_complexity"] = complexity;
}

// From zero (warm = false) or from the solution for a b with its phase 0.05 off (warm = true).
void solve(benchmark::State& state, bool warm) {
  const pde::ChartGrids& g = bunny(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  arena.execute([&] {
    const pde::PoissonSolver solver(g.topology, g.operators);
    const std::vector<double> b = load(g, 0.0);
    std::vector<double> start(b.size(), 0.0);
    if (warm) {
      pde::PoissonOptions tight;
      tight.tolerance = 1e-8;
      pde::PoissonSolver(g.topology, g.operators, tight).solve(load(g, 0.05), start);
    }
    std::vector<double> x;
    pde::PoissonStats s;
    for (auto _ : state) {
      x = start;
      s = solver.solve(b, x);
      benchmark::DoNotOptimize(x.data());
    }
    state.counters["iterations"] = s.iterations;
    state.counters["initial_residual"] = s.initial_residual;
    state.counters["residual"] = s.residual;
    state.counters["samples"] = static_cast<double>(b.size());
  });
}

void BM_PoissonSolveZero(benchmark::State& state) { solve(state, false); }
void BM_PoissonSolveWarm(benchmark::State& state) { solve(state, true); }

void sizes(benchmark::internal::Benchmark* b) {
  b->Args({512, 1})->Args({512, 2})->Args({1024, 2})->Args({2048, 2});
}
BENCHMARK(BM_PoissonSetup)->Apply(sizes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PoissonSolveZero)->Apply(sizes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PoissonSolveWarm)->Apply(sizes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
