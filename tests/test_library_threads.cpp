// A library does not print: oneTBB says "TBB Warning: The number of workers is currently limited
// to ..." on stderr when an arena asks for more threads than it runs, and the library's arenas
// never ask for more (mesh::arena_threads). The results are those of one thread.

#include <gtest/gtest.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pipeline/make_atlas.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <functional>
#include <string>

#include <rectatlas/mesh/parallel.h>

namespace rectatlas {
namespace {

constexpr int kTooMany = 1024;

// What fn prints on stderr, with oneTBB's warning armed: it is said once, then kept quiet until
// the worker limit changes, so the limit is changed and changed back first (after a parallel
// loop on this thread, for the warning only comes once oneTBB runs).
std::string stderr_of(const std::function<void()>& fn) {
  tbb::parallel_for(0, 2, [](int) {});
  {
    const tbb::global_control rearm(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(tbb::info::default_concurrency()) + 1);
  }
  testing::internal::CaptureStderr();
  fn();
  return testing::internal::GetCapturedStderr();
}

// Whether the checks below can fail here: an arena of kTooMany threads makes oneTBB warn.
bool warning_shows() {
  const std::string said = stderr_of([] {
    tbb::task_arena arena(kTooMany);
    arena.execute([] { tbb::parallel_for(0, 2, [](int) {}); });
  });
  return said.find("TBB Warning") != std::string::npos;
}

constexpr const char* kNoWarning =
    "this oneTBB does not warn about an arena of too many threads: the checks could not fail";

const Mesh& creature() {
  static const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 3000);
  return mesh;
}

TEST(LibraryThreads, ArenaThreads) {
  EXPECT_EQ(mesh::arena_threads(0), int{tbb::task_arena::automatic});
  EXPECT_EQ(mesh::arena_threads(1), 1);
  EXPECT_EQ(mesh::arena_threads(kTooMany), tbb::info::default_concurrency());
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_EQ(mesh::arena_threads(kTooMany), 1);
  }
}

TEST(LibraryThreads, ClusterPrintsNothing) {
  if (!warning_shows()) GTEST_SKIP() << kNoWarning;
  cluster::ClusterOptions one, many;
  one.threads = 1;
  many.threads = kTooMany;
  const cluster::Clustering a = cluster::cluster(creature(), one);
  cluster::Clustering b;
  EXPECT_EQ(stderr_of([&] { b = cluster::cluster(creature(), many); }), "");
  EXPECT_EQ(a.face_cluster, b.face_cluster);
}

// parameterize's own arena, then the embedding's and the optimization's, each asked for too
// many threads alone (the warning is said once: each needs its own call).
TEST(LibraryThreads, ParameterizePrintsNothing) {
  if (!warning_shows()) GTEST_SKIP() << kNoWarning;
  const cluster::Clustering c = cluster::cluster(creature());
  chart::ChartOptions one;
  one.threads = 1;
  const chart::ChartSet want = chart::parameterize(creature(), c, one);
  chart::ChartOptions whole = one, embedding = one, optimization = one;
  whole.threads = kTooMany;
  embedding.embedding.threads = kTooMany;
  optimization.optimization.threads = kTooMany;
  for (const chart::ChartOptions* o : {&whole, &embedding, &optimization}) {
    chart::ChartSet got;
    EXPECT_EQ(stderr_of([&] { got = chart::parameterize(creature(), c, *o); }), "");
    ASSERT_EQ(got.corner_uv.size(), want.corner_uv.size());
    for (std::size_t f = 0; f < got.corner_uv.size(); ++f)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(got.corner_uv[f][k], want.corner_uv[f][k]) << f;
  }
}

TEST(LibraryThreads, SampleGeometryPrintsNothing) {
  if (!warning_shows()) GTEST_SKIP() << kNoWarning;
  AtlasOptions options;
  options.chart.resolution = 128;
  const AtlasResult made = make_atlas(creature(), options);
  atlas::GeometryImageOptions one, many;
  one.threads = 1;
  many.threads = kTooMany;
  const atlas::GeometryImage a = atlas::sample_geometry(made.charts, made.atlas, one);
  atlas::GeometryImage b;
  EXPECT_EQ(stderr_of([&] { b = atlas::sample_geometry(made.charts, made.atlas, many); }), "");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.normals, b.normals);
}

// The whole pipeline with every count too high.
TEST(LibraryThreads, MakeAtlasPrintsNothing) {
  if (!warning_shows()) GTEST_SKIP() << kNoWarning;
  AtlasOptions one, many;
  one.chart.resolution = many.chart.resolution = 128;
  one.chart.threads = one.cluster.threads = 1;
  many.chart.threads = many.cluster.threads = kTooMany;
  const AtlasResult a = make_atlas(creature(), one);
  AtlasResult b;
  EXPECT_EQ(stderr_of([&] { b = make_atlas(creature(), many); }), "");
  EXPECT_EQ(a.charts.clustering.face_cluster, b.charts.clustering.face_cluster);
  EXPECT_EQ(a.metrics.stretch_efficiency, b.metrics.stretch_efficiency);
  EXPECT_EQ(a.atlas.width, b.atlas.width);
}

}  // namespace
}  // namespace rectatlas
