// Bilateral smoothing iterations on the dragon's chart grids at about 1.4 M samples
// (--resolution 1350), 5 × 5 window, halo exchanged every iteration, at 1 and 2 threads (one
// task arena for the run): the plain filter of Fleishman et al. (grid normals, the paper's 7 it/s
// on its GPU), the mid-normal update on grid normals, and the default (the mid-normal update
// after four passes of the normal filter).
//   build/release/bench/bench_smoothing [--benchmark_filter=...]

#include <rectatlas/io/read.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/smoothing.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <string>

namespace {

using namespace rectatlas;

const pde::ChartGrids& dragon() {
  static const pde::ChartGrids grids = [] {
    const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/dragon.obj").mesh;
    AtlasOptions o;
    o.chart.resolution = 1350;
    const AtlasResult made = make_atlas(mesh, o);
    pde::GridOptions go;
    go.halo = 2;
    go.boundary = pde::Boundary::kDirichlet;
    return pde::make_chart_grids(made.charts, atlas::side_by_side(made.atlas), go);
  }();
  return grids;
}

// range(0): threads; range(1): normal filter passes; range(2): 1 for Fleishman's update, 0 for
// the mid-normal one. Timed: the iterations alone, 10 a run.
void BM_SmoothingIteration(benchmark::State& state) {
  const pde::ChartGrids& g = dragon();
  pde::SmoothingOptions o;
  o.iterations = 10;
  o.normal_iterations = static_cast<int>(state.range(1));
  o.method =
      state.range(2) != 0 ? pde::SmoothingMethod::kFleishman : pde::SmoothingMethod::kMidNormal;
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  arena.execute([&] {
    for (auto _ : state) {
      const pde::SmoothingResult r = pde::smooth_positions(g, o);
      state.SetIterationTime(r.seconds_iterations / o.iterations);
      benchmark::DoNotOptimize(r.positions.values.data());
    }
  });
  const auto samples = static_cast<double>(g.topology.num_samples());
  state.counters["samples"] = samples;
  state.counters["it_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["neighbour_evals_per_s"] =
      benchmark::Counter(samples * 25.0 * (1.0 + static_cast<double>(o.normal_iterations)),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SmoothingIteration)
    ->Args({1, 0, 1})
    ->Args({2, 0, 1})
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Args({2, 4, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
