// Fast marching on the chart grids (src/pde/geodesics.cpp) against exact distances: the great
// circle on the unit sphere, whose error must fall as the resolution doubles; the plane across
// chart borders; paths against those distances; and the same bits on 1 and 2 threads.

#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/geodesics.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector3d;

struct Error {
  double mean = 0.0, max = 0.0;
  std::size_t samples = 0;
};

// Relative error of the march against `exact` (a function of the sample's position) over the
// samples whose exact distance is at least `near`.
template <class Exact>
Error sample_error(const pde::ChartGrids& g, const pde::GeodesicResult& d, double near,
                   Exact&& exact) {
  Error e;
  for (std::size_t p = 0; p < d.distance.size(); ++p) {
    const double want = exact(g.positions.values[g.halo.owner_slot[p]]);
    if (want < near) continue;
    const double r = std::abs(d.distance[p] - want) / want;
    e.mean += r;
    e.max = std::max(e.max, r);
    ++e.samples;
  }
  e.mean /= static_cast<double>(std::max<std::size_t>(e.samples, 1));
  return e;
}

struct Sphere {
  AtlasResult made;
  pde::ChartGrids grids;
};

// The unit sphere's atlas with its samples projected onto the sphere (the mesh is a polyhedron;
// its faceting would bound the error otherwise).
Sphere sphere(int resolution, int threads = 0) {
  AtlasOptions o;
  o.chart.resolution = resolution;
  Sphere s{make_atlas(shapes::sphere(24, 12), o), {}};
  pde::GridOptions go;
  go.threads = threads;
  s.grids = pde::make_chart_grids(s.made.charts, s.made.atlas, go);
  for (Vector3d& x : s.grids.positions.values)
    if (std::isfinite(x.x())) x.normalize();
  return s;
}

constexpr Index kSphereSource = 100;  // a vertex of latitude band 4, away from the poles

Error sphere_error(const Sphere& s, const pde::GeodesicResult& d) {
  const Vector3d c = d.source_points[0];
  return sample_error(s.grids, d, 0.3, [&](const Vector3d& x) {
    return std::acos(std::clamp(x.dot(c), -1.0, 1.0));
  });
}

TEST(PdeGeodesics, SphereAgainstTheGreatCircleConverges) {
  const int low = RECTATLAS_TEST_ASAN ? 64 : 128;
  Error errors[2];
  for (int n = 0; n < 2; ++n) {
    const Sphere s = sphere(low << n);
    const pde::GeodesicSource src[] = {pde::GeodesicSource::at_vertex(kSphereSource)};
    const pde::GeodesicResult d = pde::geodesic_distance(s.grids, s.made.charts, src);
    EXPECT_EQ(d.reached, d.distance.size());
    EXPECT_LT(d.max_value, std::numbers::pi * 1.002);
    // The farthest sample is within two sample spacings of the antipode (at 64 texels under
    // ASan: 3.0469, π less 1.3 spacings).
    const double spacing = std::sqrt(4.0 * std::numbers::pi / static_cast<double>(d.reached));
    EXPECT_GT(d.max_value, std::numbers::pi - 2.0 * spacing);
    errors[n] = sphere_error(s, d);
    std::printf("sphere at %d: %zu samples, mean relative error %.5f, max %.5f\n", low << n,
                d.distance.size(), errors[n].mean, errors[n].max);
  }
  EXPECT_LT(errors[0].mean, 0.01);
  EXPECT_LT(errors[1].mean, 0.7 * errors[0].mean);
  EXPECT_LT(errors[1].max, errors[0].max);
}

TEST(PdeGeodesics, PlaneAcrossChartBorders) {
  AtlasOptions o;
  o.chart.resolution = 128;
  const AtlasResult made = make_atlas(shapes::grid(8, 8), o);
  ASSERT_GT(made.charts.rectangles.size(), 1U);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  // Vertex (2, 3) of the 9 × 9 grid: sources off the centre, fronts through several charts.
  const pde::GeodesicSource src[] = {pde::GeodesicSource::at_vertex(3 * 9 + 2)};
  const pde::GeodesicResult d = pde::geodesic_distance(g, made.charts, src);
  const Vector3d c = d.source_points[0];
  ASSERT_NEAR(c.x(), 0.25, 1e-12);
  const Error e = sample_error(g, d, 0.05, [&](const Vector3d& x) { return (x - c).norm(); });
  std::printf("plane: %zu charts, %zu samples, mean relative error %.5f, max %.5f\n",
              made.charts.rectangles.size(), d.distance.size(), e.mean, e.max);
  EXPECT_LT(e.mean, 0.002);
  EXPECT_LT(e.max, 0.01);
  // The path from the far corner is the straight segment.
  const pde::GeodesicPath path =
      pde::geodesic_path(g, made.charts, d, pde::GeodesicSource::at_vertex(9 * 9 - 1));
  const double straight = (Vector3d(1, 1, 0) - c).norm();
  EXPECT_TRUE(path.reached);
  EXPECT_NEAR(path.length, straight, 0.01 * straight);
  double off = 0.0;
  for (const Vector3d& x : path.points) {
    const Vector3d along = (Vector3d(1, 1, 0) - c).normalized();
    off = std::max(off, ((x - c) - (x - c).dot(along) * along).norm());
  }
  EXPECT_LT(off, 0.01);
}

TEST(PdeGeodesics, SpherePathIsTheGreatCircle) {
  const Sphere s = sphere(128);
  const pde::GeodesicSource src[] = {pde::GeodesicSource::at_vertex(kSphereSource)};
  const pde::GeodesicResult d = pde::geodesic_distance(s.grids, s.made.charts, src);
  const Index target = 200;  // latitude band 8, on the other side
  const pde::GeodesicPath path =
      pde::geodesic_path(s.grids, s.made.charts, d, pde::GeodesicSource::at_vertex(target));
  const Vector3d a = s.made.charts.mesh.position(Vertex(target));
  const double arc = std::acos(std::clamp(a.dot(d.source_points[0]), -1.0, 1.0));
  EXPECT_TRUE(path.reached);
  EXPECT_NEAR(path.length, arc, 0.02 * arc);
  // Every point on the plane of the great circle through both ends.
  const Vector3d normal = a.cross(d.source_points[0]).normalized();
  for (const Vector3d& x : path.points) EXPECT_LT(std::abs(x.dot(normal)), 0.03);
}

TEST(PdeGeodesics, BitIdenticalOnOneAndTwoThreads) {
  std::vector<double> runs[2];
  for (int n = 0; n < 2; ++n) {
    const int threads = n + 1;
    const Sphere s = sphere(RECTATLAS_TEST_ASAN ? 64 : 128, threads);
    tbb::task_arena(threads).execute([&] {
      const pde::GeodesicSource src[] = {pde::GeodesicSource::at_vertex(kSphereSource),
                                         pde::GeodesicSource::at_vertex(7)};
      const pde::GeodesicResult d = pde::geodesic_distance(s.grids, s.made.charts, src);
      runs[n] = d.distance;
      runs[n].insert(runs[n].end(), d.field.values.begin(), d.field.values.end());
    });
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  EXPECT_EQ(std::memcmp(runs[0].data(), runs[1].data(), runs[0].size() * sizeof(double)), 0);
}

TEST(PdeGeodesics, TwoSourcesTakeTheNearest) {
  const Sphere s = sphere(64);
  const pde::GeodesicSource a[] = {pde::GeodesicSource::at_vertex(kSphereSource)};
  atlas::SurfacePoint p;
  p.face = 300;
  p.weights = {0.2, 0.3, 0.5};
  const pde::GeodesicSource b[] = {pde::GeodesicSource::at_point(p)};
  const pde::GeodesicSource both[] = {a[0], b[0]};
  const auto da = pde::geodesic_distance(s.grids, s.made.charts, a);
  const auto db = pde::geodesic_distance(s.grids, s.made.charts, b);
  const auto dab = pde::geodesic_distance(s.grids, s.made.charts, both);
  std::size_t differ = 0;
  double worst = 0.0;
  for (std::size_t q = 0; q < dab.distance.size(); ++q) {
    const double want = std::min(da.distance[q], db.distance[q]);
    const double r = std::abs(dab.distance[q] - want) / want;
    worst = std::max(worst, r);
    if (r > 1e-3) ++differ;
  }
  // A triangle that sees both fronts updates along its edges only (two fronts are no one point
  // source), so the merged march is the nearer front's everywhere.
  std::printf("two sources: %zu of %zu samples differ from the nearer front, by at most %.4f\n",
              differ, dab.distance.size(), worst);
  EXPECT_LT(differ, dab.distance.size() / 200);
  EXPECT_LT(worst, 0.005);
}

TEST(PdeGeodesics, UsageErrors) {
  const Sphere s = sphere(64);
  const std::size_t n = s.made.charts.mesh.num_vertices();
  const pde::GeodesicSource out_of_range[] = {pde::GeodesicSource::at_vertex(Index(n))};
  test::expect_usage_error([&] { pde::geodesic_distance(s.grids, s.made.charts, out_of_range); },
                           "geodesic distance: vertex " + std::to_string(n) +
                               " out of range (the mesh has " + std::to_string(n) + ")");
  atlas::SurfacePoint p;
  p.face = 0;
  p.weights = {std::nan(""), 0.5, 0.5};
  const pde::GeodesicSource nan_point[] = {pde::GeodesicSource::at_point(p)};
  test::expect_usage_error([&] { pde::geodesic_distance(s.grids, s.made.charts, nan_point); },
                           "geodesic distance: barycentric weights (nan, 0.5, 0.5) are not a "
                           "point of face 0");
  test::expect_usage_error(
      [&] { pde::geodesic_distance(s.grids, s.made.charts, std::span<pde::GeodesicSource>()); },
      "geodesic distance: no source");
}

}  // namespace
}  // namespace rectatlas
