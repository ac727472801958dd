// The mesh layer's small shared helpers: the 2D cross product and orientation, the angles, the
// stopwatch and the parallel loops.
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace rectatlas {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

TEST(Helpers, Cross2IsTheSignedParallelogramArea) {
  EXPECT_EQ(mesh::cross2(Vector2d(1, 0), Vector2d(0, 1)), 1.0);
  EXPECT_EQ(mesh::cross2(Vector2d(0, 1), Vector2d(1, 0)), -1.0);
  EXPECT_EQ(mesh::cross2(Vector2d(2, 3), Vector2d(4, 5)), 2.0 * 5.0 - 3.0 * 4.0);
  EXPECT_EQ(mesh::cross2(Vector2d(2, 3), Vector2d(-4, -6)), 0.0);
}

TEST(Helpers, Orient2IsTwiceTheSignedTriangleArea) {
  const Vector2d a(0, 0), b(4, 0), c(0, 3);
  EXPECT_EQ(mesh::orient2(a, b, c), 12.0);
  // Exact on small integers: the same under a cyclic shift, negated by a swap.
  EXPECT_EQ(mesh::orient2(b, c, a), 12.0);
  EXPECT_EQ(mesh::orient2(c, a, b), 12.0);
  EXPECT_EQ(mesh::orient2(a, c, b), -12.0);
  EXPECT_EQ(mesh::orient2(Vector2d(1, 1), Vector2d(2, 2), Vector2d(5, 5)), 0.0);
}

// The copies it replaced computed (b − a) × (c − a) written out; the atlas's bytes depend on
// getting exactly those bits, not the shoelace form or another rounding of the same area.
TEST(Helpers, Orient2HasTheBitsOfTheWrittenOutFormula) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const Vector2d a(u(rng), u(rng)), b(u(rng), u(rng)), c(u(rng), u(rng));
    const double written = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    ASSERT_EQ(mesh::orient2(a, b, c), written) << i;
  }
}

TEST(Helpers, AnglesAreAccurateNearZeroAndNearPi) {
  EXPECT_DOUBLE_EQ(mesh::angle_between(Vector3d::UnitX(), Vector3d::UnitY()), kPi / 2);
  EXPECT_EQ(mesh::angle_between(Vector3d(2, 0, 0), Vector3d(3, 0, 0)), 0.0);
  // acos(a · b / |a||b|) gives 0 for the first and π for the second: the cosine rounds to ±1.
  const double tiny = 1e-9;
  EXPECT_NEAR(mesh::angle_between(Vector3d(1, 0, 0), Vector3d(1, tiny, 0)), tiny, 1e-20);
  EXPECT_NEAR(mesh::angle_between(Vector3d(1, 0, 0), Vector3d(-1, tiny, 0)), kPi - tiny, 1e-15);
  EXPECT_NEAR(mesh::angle_between(Vector3d(0, 0, 5), Vector3d(1, 0, 1)), kPi / 4, 1e-15);
}

TEST(Helpers, CornerAnglesOfATriangleAddUpToPi) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Vector3d p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng)), r(u(rng), u(rng), u(rng));
    const double at_p = mesh::corner_angle(p, q, r);
    EXPECT_EQ(at_p, mesh::angle_between(q - p, r - p));
    EXPECT_EQ(at_p, mesh::corner_angle(p, r, q));
    EXPECT_NEAR(at_p + mesh::corner_angle(q, r, p) + mesh::corner_angle(r, p, q), kPi, 1e-12) << i;
  }
}

// No durations asserted (the machine's load sets them), only the order the clock guarantees.
TEST(Helpers, StopwatchRestartsAndLaps) {
  mesh::Stopwatch whole;
  const mesh::Stopwatch copy = whole;  // the same start
  mesh::Stopwatch later = whole;
  later.restart();
  const double since_restart = later.seconds();
  EXPECT_GE(since_restart, 0.0);
  EXPECT_LE(since_restart, whole.seconds());
  const double first_lap = whole.lap();
  const double since_lap = whole.seconds();
  const double since_start = copy.seconds();
  EXPECT_GE(first_lap, 0.0);
  EXPECT_LE(first_lap, since_start);
  EXPECT_LE(since_lap, since_start);
}

TEST(Helpers, ParallelForVisitsEveryIndexOnce) {
  for (const int threads : {1, 4})
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{50000}})
      for (const std::size_t grain : {std::size_t{1}, std::size_t{64}, std::size_t{1} << 16}) {
        std::vector<std::atomic<int>> visits(n);
        mesh::in_arena(threads, [&] {
          mesh::parallel_for(n, grain, [&](std::size_t i) { visits[i].fetch_add(1); });
        });
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(visits[i].load(), 1) << threads << " threads, n " << n << ", grain " << grain;
      }
}

TEST(Helpers, ParallelForKeepsToItsRange) {
  std::vector<std::atomic<int>> visits(40);
  mesh::parallel_for(std::uint32_t{5}, std::uint32_t{30}, 4,
                     [&](std::uint32_t i) { visits[i].fetch_add(1); });
  for (std::size_t i = 0; i < visits.size(); ++i)
    EXPECT_EQ(visits[i].load(), i >= 5 && i < 30 ? 1 : 0) << i;
}

TEST(Helpers, ParallelForChunksCoverTheRangeOnce) {
  for (const std::size_t grain : {std::size_t{1}, std::size_t{100}, std::size_t{5000}}) {
    std::mutex m;
    std::vector<std::pair<int, int>> chunks;
    mesh::in_arena(4, [&] {
      mesh::parallel_for_chunks(0, 5000, grain, [&](int begin, int end) {
        const std::lock_guard<std::mutex> lock(m);
        chunks.emplace_back(begin, end);
      });
    });
    std::sort(chunks.begin(), chunks.end());
    ASSERT_FALSE(chunks.empty());
    EXPECT_EQ(chunks.front().first, 0);
    EXPECT_EQ(chunks.back().second, 5000);
    for (std::size_t k = 0; k < chunks.size(); ++k) {
      EXPECT_LT(chunks[k].first, chunks[k].second) << grain;
      if (k > 0) {
        EXPECT_EQ(chunks[k].first, chunks[k - 1].second) << grain;
      }
    }
    // A range no longer than the grain is never split.
    if (grain >= 5000) {
      EXPECT_EQ(chunks.size(), 1U);
    }
  }
}

TEST(Helpers, InArenaRunsWithThatConcurrencyAndReturnsTheResult) {
  EXPECT_EQ(mesh::in_arena(1, [] { return tbb::this_task_arena::max_concurrency(); }), 1);
  EXPECT_EQ(mesh::in_arena(0, [] { return tbb::this_task_arena::max_concurrency(); }),
            tbb::this_task_arena::max_concurrency());
  EXPECT_EQ(mesh::in_arena(2, [] { return 42; }), 42);
}

}  // namespace
}  // namespace rectatlas
