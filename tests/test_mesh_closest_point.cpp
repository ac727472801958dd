// The closest-point tree and the surface distance against brute force and known answers.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/surface_distance.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector3d;
using mesh::ClosestPoint;
using mesh::TriangleSpans;
using mesh::TriangleTree;
using Tri = std::array<Index, 3>;

// The nearest point of a segment, written apart from the library's.
Vector3d on_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// An independent reference: the projection onto the plane when it falls inside (barycentric
// coordinates from a 2x2 solve), else the nearest of the three edges.
double reference_squared_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                  const Vector3d& c) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3d& q : {on_segment(p, a, b), on_segment(p, b, c), on_segment(p, c, a)})
    best = std::min(best, (p - q).squaredNorm());
  const Vector3d e1 = b - a, e2 = c - a, r = p - a;
  const double m11 = e1.dot(e1), m12 = e1.dot(e2), m22 = e2.dot(e2);
  const double det = m11 * m22 - m12 * m12;
  if (det > 1e-12 * m11 * m22) {
    const double v = (m22 * e1.dot(r) - m12 * e2.dot(r)) / det;
    const double w = (m11 * e2.dot(r) - m12 * e1.dot(r)) / det;
    if (v >= 0 && w >= 0 && v + w <= 1)
      best = std::min(best, (p - (a + v * e1 + w * e2)).squaredNorm());
  }
  return best;
}

// The result is a point of the triangle that its weights reproduce, at the distance it says.
void expect_consistent(const ClosestPoint& q, const Vector3d& p, const Vector3d& a,
                       const Vector3d& b, const Vector3d& c) {
  const double scale = std::max({a.norm(), b.norm(), c.norm(), p.norm(), 1.0});
  EXPECT_NEAR(q.barycentric.sum(), 1.0, 1e-12);
  EXPECT_GE(q.barycentric.minCoeff(), -1e-12);
  const Vector3d from_weights = q.barycentric[0] * a + q.barycentric[1] * b + q.barycentric[2] * c;
  EXPECT_LE((from_weights - q.point).norm(), 1e-12 * scale);
  EXPECT_NEAR(q.squared_distance, (p - q.point).squaredNorm(), 1e-14 * scale * scale);
}

TEST(MeshClosestPoint, TriangleAgainstReference) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const auto random_point = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int tri = 0; tri < 200; ++tri) {
    const Vector3d a = random_point(), b = random_point();
    // Every fourth triangle is a sliver: c just off the line through a and b.
    const Vector3d c = tri % 4 == 3 ? 0.3 * a + 0.7 * b + 1e-4 * random_point() : random_point();
    for (int k = 0; k < 50; ++k) {
      const Vector3d p = random_point();
      const ClosestPoint q = mesh::closest_point_on_triangle(p, a, b, c);
      const double ref = reference_squared_distance(p, a, b, c);
      EXPECT_NEAR(q.squared_distance, ref, 1e-12 * (1.0 + ref)) << "triangle " << tri;
      expect_consistent(q, p, a, b, c);
    }
  }
}

TEST(MeshClosestPoint, DegenerateTriangles) {
  const Vector3d a(0, 0, 0), b(2, 0, 0), mid(1, 0, 0);
  const Vector3d p(0.5, 1.0, 0.0);
  // Collinear corners: the segment from a to b.
  ClosestPoint q = mesh::closest_point_on_triangle(p, a, b, mid);
  EXPECT_NEAR(q.squared_distance, 1.0, 1e-15);
  EXPECT_NEAR((q.point - Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-15);
  expect_consistent(q, p, a, b, mid);
  // Two corners the same: again the segment.
  q = mesh::closest_point_on_triangle(p, a, b, b);
  EXPECT_NEAR(q.squared_distance, 1.0, 1e-15);
  expect_consistent(q, p, a, b, b);
  // All three the same: the point.
  q = mesh::closest_point_on_triangle(p, mid, mid, mid);
  EXPECT_DOUBLE_EQ(q.squared_distance, 1.25);
  EXPECT_EQ(q.point, mid);

  // A tree of degenerate triangles (one repeats an index) beside a proper one: the proper one
  // wins where it is nearer, the segments elsewhere, and no weight is NaN.
  const std::vector<Vector3d> pos = {a, b, mid, {0, 0, 5}, {1, 0, 5}, {0, 1, 5}};
  const std::vector<Tri> tris = {{0, 1, 2}, {1, 1, 2}, {2, 2, 2}, {3, 4, 5}};
  const TriangleTree tree(TriangleSpans{pos, tris});
  const ClosestPoint low = tree.closest({1.5, 0.0, 1.0});
  EXPECT_TRUE(low.found());
  EXPECT_NEAR(low.squared_distance, 1.0, 1e-15);
  EXPECT_TRUE(low.barycentric.allFinite());
  const ClosestPoint high = tree.closest({0.2, 0.2, 4.0});
  EXPECT_EQ(high.triangle, 3U);
  EXPECT_NEAR(high.squared_distance, 1.0, 1e-15);
}

// Random queries in the box grown by half its size and near the surface, each against every
// triangle: the tree evaluates the same function, so the minimum agrees to the bit.
void expect_brute_force(const Mesh& m, int queries, unsigned seed) {
  const TriangleTree tree(m);
  ASSERT_EQ(tree.num_triangles(), m.num_faces());
  const mesh::BoundingBox box = mesh::bounding_box(m);
  const Vector3d size = box.max - box.min;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> vertex(0, m.num_vertices() - 1);
  const std::vector<std::array<Index, 3>> tris = mesh::mesh_triangles(m);
  const auto& pos = m.positions();
  for (int k = 0; k < queries; ++k) {
    Vector3d p;
    if (k % 2 == 0) {
      p = box.min - 0.25 * size + 1.5 * Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(size);
    } else {
      p = pos[vertex(rng)] + 0.01 * box.diagonal() * Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0.0);
    }
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : tris)
      best = std::min(
          best,
          mesh::closest_point_on_triangle(p, pos[t[0]], pos[t[1]], pos[t[2]]).squared_distance);
    const ClosestPoint q = tree.closest(p);
    ASSERT_TRUE(q.found());
    EXPECT_EQ(q.squared_distance, best) << "query " << k;
    const auto& t = tris[q.triangle];
    expect_consistent(q, p, pos[t[0]], pos[t[1]], pos[t[2]]);
  }
}

TEST(MeshClosestPoint, TreeMatchesBruteForceOnShape) {
  const Mesh m = shapes::make_shape(shapes::Shape::kCreature, RECTATLAS_TEST_ASAN ? 2000 : 10000);
  expect_brute_force(m, RECTATLAS_TEST_ASAN ? 100 : 1000, 1);
}

TEST(MeshClosestPoint, TreeMatchesBruteForceOnSpot) {
  const Mesh m = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj").mesh;
  expect_brute_force(m, RECTATLAS_TEST_ASAN ? 100 : 1000, 2);
}

TEST(MeshClosestPoint, SameTreeOnAnyThreadCount) {
  // Above 8192 triangles the top levels are split before the subtrees are built in parallel.
  const Mesh m = shapes::make_shape(shapes::Shape::kTorus, RECTATLAS_TEST_ASAN ? 20000 : 60000);
  const TriangleTree one(m, 1), two(m, 2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 2000; ++k) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const ClosestPoint a = one.closest(p), b = two.closest(p);
    EXPECT_EQ(a.triangle, b.triangle);
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.squared_distance, b.squared_distance);
  }
}

TEST(MeshClosestPoint, BatchEqualsOneByOne) {
  const Mesh m = shapes::make_shape(shapes::Shape::kCreature, 5000);
  const TriangleTree tree(m);
  // Points along the surface (the hint of the previous one helps) and random ones.
  std::vector<Vector3d> points;
  for (const Vector3d& p : m.positions()) points.push_back(1.01 * p);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 1000; ++k) points.emplace_back(u(rng), u(rng), u(rng));
  for (const int threads : {1, 2}) {
    std::vector<double> d2(points.size());
    tree.squared_distances(points, d2, threads);
    for (std::size_t i = 0; i < points.size(); ++i)
      ASSERT_EQ(d2[i], tree.closest(points[i]).squared_distance) << "point " << i;
  }
  std::vector<double> short_out(3);
  test::expect_usage_error([&] { tree.squared_distances(points, short_out); },
                           "TriangleTree::squared_distances: " + std::to_string(points.size()) +
                               " points but out holds 3");
}

TEST(MeshClosestPoint, UpperBound) {
  const Mesh m = shapes::sphere(32, 16);
  const TriangleTree tree(m);
  const Vector3d p(0.3, 2.0, -0.4);
  const ClosestPoint exact = tree.closest(p);
  ASSERT_TRUE(exact.found());
  EXPECT_FALSE(tree.closest(p, 0.99 * exact.squared_distance).found());
  EXPECT_FALSE(tree.closest(p, -1.0).found());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(tree.closest({inf, 0.0, 0.0}).found());
  EXPECT_FALSE(tree.closest({std::nan(""), 0.0, 0.0}).found());
  // The bound is inclusive.
  const ClosestPoint at_bound = tree.closest(p, exact.squared_distance);
  EXPECT_EQ(at_bound.squared_distance, exact.squared_distance);
  const ClosestPoint wide = tree.closest(p, 2.0 * exact.squared_distance);
  EXPECT_EQ(wide.triangle, exact.triangle);
  EXPECT_EQ(wide.point, exact.point);
}

TEST(MeshClosestPoint, EmptyAndBadInput) {
  const std::vector<Vector3d> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  test::expect_usage_error(
      [&] {
        (void)TriangleTree(TriangleSpans{pos, {}});
      },
      "TriangleTree: triangles is empty");
  test::expect_usage_error([] { (void)TriangleTree(Mesh{}); },
                           "TriangleTree: the mesh has no faces");
  const std::vector<Tri> bad = {{0, 1, 3}};
  test::expect_usage_error(
      [&] {
        (void)TriangleTree(TriangleSpans{pos, bad});
      },
      "TriangleTree: triangle 0 has vertex index 3, out of range of positions (3)");
  const std::vector<Tri> one = {{0, 1, 2}};
  const TriangleSpans ok{pos, one};
  test::expect_usage_error(
      [&] {
        mesh::surface_distance(TriangleSpans{pos, {}}, ok);
      },
      "surface_distance: a.triangles is empty");
  test::expect_usage_error([&] { mesh::surface_distance(ok, TriangleSpans{}); },
                           "surface_distance: b.triangles is empty");
  test::expect_usage_error([&] { mesh::surface_distance(Mesh{}, shapes::single_triangle()); },
                           "surface_distance: mesh a has no faces");
  mesh::SurfaceDistanceOptions o;
  o.samples_per_area = -1.0;
  test::expect_usage_error(
      [&] { mesh::surface_distance(ok, ok, o); },
      "surface_distance: samples_per_area must be finite and at least 0, not -1");
}

Mesh moved(const Mesh& m, const Vector3d& by, double scale = 1.0) {
  std::vector<Vector3d> pos = m.positions();
  for (Vector3d& p : pos) p = scale * p + by;
  return Mesh::from_triangles(std::move(pos), mesh::mesh_triangles(m));
}

TEST(MeshSurfaceDistance, PlaneAndMovedPlane) {
  const Mesh a = shapes::grid(10, 10);
  const double d = 0.05;
  const Mesh b = moved(a, {0, 0, d});
  const mesh::SurfaceDistanceResult r = mesh::surface_distance(a, b);
  for (const mesh::DirectedDistance& dd : {r.a_to_b, r.b_to_a}) {
    EXPECT_NEAR(dd.mean, d, 1e-14);
    EXPECT_NEAR(dd.rms, d, 1e-14);
    EXPECT_NEAR(dd.max, d, 1e-14);
    // 121 vertices and about 100000 face samples.
    EXPECT_NEAR(static_cast<double>(dd.samples), 121.0 + 100000.0, 1.0);
  }
  EXPECT_NEAR(r.hausdorff, d, 1e-14);
  EXPECT_NEAR(r.mean, d, 1e-14);
  EXPECT_EQ(r.samples, r.a_to_b.samples + r.b_to_a.samples);
}

// How far the mesh strays inside its sphere of radius r: r minus its faces' least distance
// from the centre (the vertices lie on the sphere, the faces within it).
double tessellation_error(const Mesh& m, double r) {
  double nearest = r;
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    const ClosestPoint q = mesh::closest_point_on_triangle(Vector3d::Zero(), m.position(v[0]),
                                                           m.position(v[1]), m.position(v[2]));
    nearest = std::min(nearest, std::sqrt(q.squared_distance));
  }
  return r - nearest;
}

TEST(MeshSurfaceDistance, SphereAndScaledSphere) {
  const Mesh a = shapes::sphere(96, 48);
  const Mesh b = moved(a, Vector3d::Zero(), 1.01);
  // A point of A lies within tess(A) inside the unit sphere, so 0.01 + [0, tess(A)] from the
  // sphere of radius 1.01, which B stays within tess(B) of: the same both ways.
  const double tolerance = tessellation_error(a, 1.0) + tessellation_error(b, 1.01);
  ASSERT_LT(tolerance, 0.003);
  mesh::SurfaceDistanceOptions o;
  o.face_samples = RECTATLAS_TEST_ASAN ? 5000 : 50000;
  const mesh::SurfaceDistanceResult r = mesh::surface_distance(a, b, o);
  EXPECT_NEAR(r.hausdorff, 0.01, tolerance);
  EXPECT_NEAR(r.a_to_b.max, 0.01, tolerance);
  EXPECT_NEAR(r.b_to_a.max, 0.01, tolerance);
  EXPECT_NEAR(r.mean, 0.01, tolerance);
  EXPECT_LE(r.a_to_b.mean, r.a_to_b.rms);
  EXPECT_LE(r.a_to_b.rms, r.a_to_b.max);
}

TEST(MeshSurfaceDistance, ItselfIsZeroAndThreadsAgree) {
  const Mesh m = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj").mesh;
  mesh::SurfaceDistanceOptions o;
  o.face_samples = RECTATLAS_TEST_ASAN ? 2000 : 20000;
  o.threads = 1;
  const mesh::SurfaceDistanceResult one = mesh::surface_distance(m, m, o);
  // The face samples are off the faces by rounding only.
  EXPECT_LT(one.hausdorff, 1e-12 * mesh::bounding_box(m).diagonal());
  o.threads = 2;
  const mesh::SurfaceDistanceResult two = mesh::surface_distance(m, m, o);
  EXPECT_EQ(one.hausdorff, two.hausdorff);

  // Against a bumped copy the distances are far from rounding; they agree to the bit.
  std::vector<Vector3d> pos = m.positions();
  for (std::size_t v = 0; v < pos.size(); v += 7) pos[v] *= 1.02;
  const Mesh bumped = Mesh::from_triangles(std::move(pos), mesh::mesh_triangles(m));
  o.threads = 1;
  const mesh::SurfaceDistanceResult b1 = mesh::surface_distance(m, bumped, o);
  o.threads = 2;
  const mesh::SurfaceDistanceResult b2 = mesh::surface_distance(m, bumped, o);
  EXPECT_GT(b1.hausdorff, 1e-3 * mesh::bounding_box(m).diagonal());
  EXPECT_EQ(b1.hausdorff, b2.hausdorff);
  EXPECT_EQ(b1.mean, b2.mean);
  EXPECT_EQ(b1.a_to_b.rms, b2.a_to_b.rms);
  EXPECT_EQ(b1.b_to_a.farthest, b2.b_to_a.farthest);
  EXPECT_EQ(b1.samples, b2.samples);
}

TEST(MeshSurfaceDistance, SamplesFollowTheArea) {
  // Two triangles, one with 3 times the other's area: 4000 samples split 1000 / 3000 (±1).
  const std::vector<Vector3d> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},
                                     {5, 0, 0}, {8, 0, 0}, {5, 1, 0}};
  const std::vector<Tri> tris = {{0, 1, 2}, {3, 4, 5}};
  mesh::SurfaceDistanceOptions o;
  o.samples_per_area = 2000.0;
  const std::vector<Vector3d> s = mesh::surface_samples(TriangleSpans{pos, tris}, o);
  ASSERT_NEAR(static_cast<double>(s.size()), 6.0 + 4000.0, 1.0);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(s[i], pos[i]);
  std::size_t small = 0;
  for (std::size_t i = 6; i < s.size(); ++i) {
    EXPECT_EQ(s[i].z(), 0.0);
    const bool in_small = s[i].x() >= 0 && s[i].y() >= 0 && s[i].x() + s[i].y() <= 1 + 1e-12;
    const bool in_large =
        s[i].x() >= 5 && s[i].y() >= 0 && (s[i].x() - 5) / 3 + s[i].y() <= 1 + 1e-12;
    EXPECT_TRUE(in_small || in_large) << s[i].transpose();
    small += in_small ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(small), 1000.0, 1.0);
}

}  // namespace
}  // namespace rectatlas
