// The pde layer's setup and its per-step kernels on the atlas of a shared mesh: chart grids
// (topology, sampling, halo plans, operators) from an atlas in memory, one halo exchange, and
// one Laplace–Beltrami stencil application, float, and one explicit reaction–diffusion step,
// at 1 and 2 threads (each in one task arena
// for the whole run, as a simulation keeps one).
// Mesh: stanford-bunny at --resolution 1024 (the atlas of `rectatlas atlas` at its defaults).
//   build/release/bench/bench_pde [--benchmark_filter=...]

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/reaction_diffusion.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <map>
#include <string>
#include <utility>

namespace {

using namespace rectatlas;

// The bunny's atlas, made once per process.
const AtlasResult& bunny() {
  static const AtlasResult made = [] {
    const Mesh mesh =
        io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/stanford-bunny.obj").mesh;
    return make_atlas(mesh);
  }();
  return made;
}

pde::GridOptions options(int threads) {
  pde::GridOptions o;
  o.threads = threads;
  return o;
}

void BM_ChartGrids(benchmark::State& state) {
  const AtlasResult& made = bunny();
  const int threads = static_cast<int>(state.range(0));
  pde::ChartGrids::Seconds s;
  std::size_t samples = 0;
  for (auto _ : state) {
    const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas, options(threads));
    s = g.seconds;
    samples = g.topology.num_samples();
    benchmark::DoNotOptimize(g.operators.area);
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["topology_s"] = s.topology;
  state.counters["sampling_s"] = s.sampling;
  state.counters["halo_s"] = s.halo;
  state.counters["operators_s"] = s.operators;
}
BENCHMARK(BM_ChartGrids)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

struct Kernels {
  pde::ChartGrids grids;
  pde::LaplaceStencil<float> stencil;
};

const Kernels& kernels(int threads) {
  static std::map<int, Kernels> made;
  if (auto it = made.find(threads); it != made.end()) return it->second;
  Kernels k{pde::make_chart_grids(bunny().charts, bunny().atlas, options(threads)), {}};
  k.stencil = pde::laplace_stencil<float>(k.grids.topology, k.grids.halo, k.grids.operators);
  return made.emplace(threads, std::move(k)).first->second;
}

void BM_Exchange(benchmark::State& state) {
  const Kernels& k = kernels(static_cast<int>(state.range(0)));
  pde::ChartField<float> f(k.grids.layout, 1.0f);
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  arena.execute([&] {
    for (auto _ : state) {
      pde::exchange(k.grids.halo, f);
      benchmark::ClobberMemory();
    }
  });
  state.counters["halo_slots"] =
      static_cast<double>(k.grids.halo.copy_dst.size() + k.grids.halo.mean_dst.size());
}
BENCHMARK(BM_Exchange)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

// One L f on every sample (the cores of all charts, synced): items are surface samples.
void BM_Laplacian(benchmark::State& state) {
  const Kernels& k = kernels(static_cast<int>(state.range(0)));
  pde::ChartField<float> f(k.grids.layout, 1.0f), out(k.grids.layout, 0.0f);
  for (std::size_t s = 0; s < f.values.size(); ++s) f.values[s] = static_cast<float>(s % 97);
  pde::exchange(k.grids.halo, f);
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  arena.execute([&] {
    for (auto _ : state) {
      pde::apply_laplacian(k.stencil, k.grids.halo, k.grids.operators, f, out);
      benchmark::ClobberMemory();
    }
  });
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(k.grids.topology.num_samples()));
  state.counters["irregular"] = static_cast<double>(k.stencil.irregular_samples);
}
BENCHMARK(BM_Laplacian)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Explicit two-species reaction–diffusion steps (Gray–Scott, the stencil, the reaction, sync and
// exchange of both species), timed over 100 steps without the setup: items are surface samples
// updated (both species each).
void BM_ReactionDiffusionStep(benchmark::State& state) {
  const Kernels& k = kernels(static_cast<int>(state.range(0)));
  pde::ReactionDiffusionOptions o;
  o.model = pde::ReactionModel::kGrayScott;
  o.steps = 100;
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  double exchange_share = 0.0;
  arena.execute([&] {
    for (auto _ : state) {
      const pde::ReactionDiffusionResult r = pde::reaction_diffusion(k.grids, o);
      state.SetIterationTime(r.seconds_steps / o.steps);
      benchmark::DoNotOptimize(r.a.values.data());
    }
    // Two exchanges a step, against the step itself.
    pde::ChartField<float> f(k.grids.layout, 1.0f);
    const mesh::Stopwatch t;
    for (int n = 0; n < 100; ++n) pde::exchange(k.grids.halo, f);
    exchange_share = 2.0 * t.seconds() / 100.0;
  });
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(k.grids.topology.num_samples()));
  state.counters["exchange_s_per_step"] = exchange_share;
}
BENCHMARK(BM_ReactionDiffusionStep)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
