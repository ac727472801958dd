// Closest points on the dragon (../shared/meshes/dragon.obj, 100K triangles): building
// mesh::TriangleTree and 1M queries (TriangleTree::squared_distances) at 1 and 2 threads, beside
// CGAL's AABB_tree (with its accelerated distance queries) on the same triangles and queries. The
// queries are seeded random points of the surface, in random order, moved off it by up to 0.1%
// (second argument 10) or 1% (100) of the bounding-box diagonal along each axis; −10 is the 0.1%
// set in Morton order. The CGAL rows also report how far its distances are from ours (max_abs_diff,
// in the mesh's units).
//   build/release/bench/bench_closest_point [--benchmark_filter=...]

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/surface_distance.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#ifdef RECTATLAS_BENCH_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#endif

namespace {

using namespace rectatlas;

constexpr std::size_t kQueries = 1000000;

const Mesh& dragon() {
  static const Mesh m = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/dragon.obj").mesh;
  return m;
}

// Sorts points along a Morton curve over the mesh's box (10 bits per axis), as a caller with
// coherent queries has them: consecutive queries then walk the same part of the tree.
void morton_sort(std::vector<Eigen::Vector3d>& points, const mesh::BoundingBox& box) {
  const auto key = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = (p - box.min).cwiseQuotient(box.max - box.min) * 1023.0;
    std::uint64_t k = 0;
    for (int bit = 0; bit < 10; ++bit)
      for (int a = 0; a < 3; ++a) {
        const auto c = static_cast<std::uint64_t>(std::clamp(r[a], 0.0, 1023.0));
        k |= ((c >> bit) & 1U) << (3 * bit + a);
      }
    return k;
  };
  std::vector<std::pair<std::uint64_t, Eigen::Vector3d>> keyed;
  keyed.reserve(points.size());
  for (const Eigen::Vector3d& p : points) keyed.emplace_back(key(p), p);
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = keyed[i].second;
}

// The queries moved off the surface by up to offset / 10000 of the diagonal; in random order,
// or Morton order where offset is negative (moved by up to −offset / 10000).
const std::vector<Eigen::Vector3d>& queries(std::int64_t offset) {
  static std::map<std::int64_t, std::vector<Eigen::Vector3d>> made;
  auto [it, added] = made.try_emplace(offset);
  if (!added) return it->second;
  if (offset < 0) {
    it->second = queries(-offset);
    morton_sort(it->second, mesh::bounding_box(dragon()));
    return it->second;
  }
  it->second = [&] {
    const Mesh& m = dragon();
    const double off = static_cast<double>(offset) * 1e-4 * mesh::bounding_box(m).diagonal();
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<Index> face(0, static_cast<Index>(m.num_faces() - 1));
    std::uniform_real_distribution<double> u(0.0, 1.0), s(-off, off);
    std::vector<Eigen::Vector3d> out(kQueries);
    for (Eigen::Vector3d& p : out) {
      const auto v = m.vertices(Face(face(rng)));
      const double r1 = std::sqrt(u(rng)), r2 = u(rng);
      p = (1 - r1) * m.position(v[0]) + r1 * (1 - r2) * m.position(v[1]) +
          r1 * r2 * m.position(v[2]) + Eigen::Vector3d(s(rng), s(rng), s(rng));
    }
    return out;
  }();
  return it->second;
}

const mesh::TriangleTree& tree() {
  static const mesh::TriangleTree t(dragon(), 1);
  return t;
}

// Squared distances of all queries, `threads` at a time.
template <class Query>
std::vector<double> run_queries(const benchmark::State& state, Query&& query) {
  const int threads = static_cast<int>(state.range(0));
  const auto& q = queries(state.range(1));
  std::vector<double> d2(q.size());
  mesh::in_arena(threads, [&] {
    mesh::parallel_for(q.size(), 1024, [&](std::size_t i) { d2[i] = query(q[i]); });
  });
  return d2;
}

void BM_TreeBuild(benchmark::State& state) {
  const Mesh& m = dragon();
  for (auto _ : state) {
    const mesh::TriangleTree t(m, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(t.num_triangles());
  }
  state.counters["triangles"] = static_cast<double>(m.num_faces());
}
BENCHMARK(BM_TreeBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TreeQueries(benchmark::State& state) {
  const mesh::TriangleTree& t = tree();
  const auto& q = queries(state.range(1));
  std::vector<double> d2(q.size());
  for (auto _ : state) {
    t.squared_distances(q, d2, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(d2.data());
  }
  state.counters["queries/s"] = benchmark::Counter(static_cast<double>(kQueries),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TreeQueries)
    ->ArgsProduct({{1, 2}, {10, 100, -10}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// surface_distance() at its defaults between the creature at 2M and at 100K triangles, the
// sizes of issue #24's quad mesh (triangulated) and its input: both trees and 1.1M + 150K
// queries.
void BM_SurfaceDistance(benchmark::State& state) {
  static const Mesh fine = shapes::make_shape(shapes::Shape::kCreature, 2000000);
  static const Mesh coarse = shapes::make_shape(shapes::Shape::kCreature, 100000);
  mesh::SurfaceDistanceOptions o;
  o.threads = static_cast<int>(state.range(0));
  mesh::SurfaceDistanceResult r;
  for (auto _ : state) r = mesh::surface_distance(fine, coarse, o);
  const double diagonal = mesh::bounding_box(fine).diagonal();
  state.counters["samples"] = static_cast<double>(r.samples);
  state.counters["hausdorff/diag"] = r.hausdorff / diagonal;
  state.counters["mean/diag"] = r.mean / diagonal;
}
BENCHMARK(BM_SurfaceDistance)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef RECTATLAS_BENCH_CGAL
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using CgalTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

const Triangles& cgal_triangles() {
  static const Triangles t = [] {
    const Mesh& m = dragon();
    Triangles out;
    const auto pt = [&](Vertex v) {
      const Eigen::Vector3d& p = m.position(v);
      return K::Point_3(p.x(), p.y(), p.z());
    };
    for (Face f : m.faces()) {
      const auto v = m.vertices(f);
      out.emplace_back(pt(v[0]), pt(v[1]), pt(v[2]));
    }
    return out;
  }();
  return t;
}

void BM_CgalBuild(benchmark::State& state) {
  const Triangles& t = cgal_triangles();
  for (auto _ : state) {
    CgalTree tree(t.begin(), t.end());
    tree.build();
    tree.accelerate_distance_queries();
    benchmark::DoNotOptimize(tree.size());
  }
}
BENCHMARK(BM_CgalBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CgalQueries(benchmark::State& state) {
  const Triangles& t = cgal_triangles();
  CgalTree cgal(t.begin(), t.end());
  cgal.build();
  cgal.accelerate_distance_queries();
  const auto ours = run_queries(
      state, [&](const Eigen::Vector3d& p) { return tree().closest(p).squared_distance; });
  std::vector<double> d2;
  for (auto _ : state) {
    d2 = run_queries(state, [&](const Eigen::Vector3d& p) {
      return cgal.squared_distance(K::Point_3(p.x(), p.y(), p.z()));
    });
    benchmark::DoNotOptimize(d2.data());
  }
  double diff = 0.0;
  for (std::size_t i = 0; i < d2.size(); ++i)
    diff = std::max(diff, std::abs(std::sqrt(d2[i]) - std::sqrt(ours[i])));
  state.counters["max_abs_diff"] = diff;
  state.counters["queries/s"] = benchmark::Counter(static_cast<double>(kQueries),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CgalQueries)
    ->ArgsProduct({{1, 2}, {10, 100, -10}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
