#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>
#include <rectatlas/param/embedding.h>
#include <rectatlas/param/stretch.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <rectatlas/param/embedding_system.h>
#include "helpers.h"

namespace rectatlas {
namespace {

using param::embed_disk;
using param::EmbeddingOptions;
using param::EmbeddingResult;
using param::EmbeddingWeights;

constexpr EmbeddingWeights kAllWeights[] = {
    EmbeddingWeights::kShapePreserving, EmbeddingWeights::kMeanValue, EmbeddingWeights::kUniform};

// The boundary vertices of a one-loop mesh in face (counter-clockwise) order. boundary_loops()
// follows the boundary half-edges, which run against the faces, so the order is reversed.
std::vector<Vertex> ccw_boundary(const Mesh& m) {
  const auto loops = mesh::boundary_loops(m);
  EXPECT_EQ(loops.size(), 1u);
  std::vector<Vertex> b;
  for (Halfedge h : loops.at(0)) b.push_back(m.from_vertex(h));
  std::reverse(b.begin(), b.end());
  return b;
}

// Boundary on a circle of the given radius, spaced by 3D arc length (a convex polygon).
std::vector<Eigen::Vector2d> circle_by_arc_length(const Mesh& m, std::span<const Vertex> b,
                                                  double radius) {
  std::vector<double> s(b.size() + 1, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    s[i + 1] = s[i] + (m.position(b[(i + 1) % b.size()]) - m.position(b[i])).norm();
  }
  std::vector<Eigen::Vector2d> uv;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double a = 2.0 * std::numbers::pi * s[i] / s.back();
    uv.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return uv;
}

EmbeddingOptions with(EmbeddingWeights w) {
  EmbeddingOptions opt;
  opt.weights = w;
  return opt;
}

double signed_area(const EmbeddingResult& r, const Mesh& m, Face f) {
  const auto v = m.vertices(f);
  const Eigen::Vector2d a = r.uv[v[1].idx()] - r.uv[v[0].idx()];
  const Eigen::Vector2d b = r.uv[v[2].idx()] - r.uv[v[0].idx()];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

TEST(Embedding, FlatGridIsReproducedByEveryWeight) {
  // Shape-preserving and mean-value weights have linear precision; uniform weights reproduce
  // this grid too because its one-rings are centrally symmetric (an affine image of a lattice).
  const Mesh m = shapes::grid(12, 9, 3.0, 2.0);
  const std::vector<Vertex> b = ccw_boundary(m);
  std::vector<Eigen::Vector2d> uv;
  for (Vertex v : b) uv.push_back(m.position(v).head<2>());
  for (EmbeddingWeights w : kAllWeights) {
    EmbeddingOptions opt;
    opt.weights = w;
    const EmbeddingResult r = embed_disk(m, b, uv, opt);
    ASSERT_EQ(r.uv.size(), m.num_vertices());
    EXPECT_EQ(r.interior_vertices, 11u * 8u);
    EXPECT_EQ(r.cholesky, w == EmbeddingWeights::kUniform);
    EXPECT_EQ(r.fallback_vertices, 0u);
    EXPECT_TRUE(r.degenerate.empty());
    for (Vertex v : m.vertices()) {
      EXPECT_NEAR((r.uv[v.idx()] - m.position(v).head<2>()).norm(), 0.0, 1e-9)
          << "weights " << static_cast<int>(w) << " vertex " << v.idx();
    }
  }
}

TEST(Embedding, LinearPrecisionOnAnIrregularPlanarMesh) {
  // Jitter the interior of a grid in its plane: only the geometric weights reproduce it.
  Mesh m = shapes::grid(10, 10);
  for (Vertex v : m.vertices()) {
    if (m.is_boundary(v)) continue;
    const double i = static_cast<double>(v.idx());
    m.position(v) += 0.03 * Eigen::Vector3d(std::sin(7.1 * i), std::cos(3.3 * i), 0.0);
  }
  const std::vector<Vertex> b = ccw_boundary(m);
  std::vector<Eigen::Vector2d> uv;
  for (Vertex v : b) uv.push_back(m.position(v).head<2>());
  for (EmbeddingWeights w : {EmbeddingWeights::kShapePreserving, EmbeddingWeights::kMeanValue}) {
    EmbeddingOptions opt;
    opt.weights = w;
    const EmbeddingResult r = embed_disk(m, b, uv, opt);
    double err = 0.0;
    for (Vertex v : m.vertices()) {
      err = std::max(err, (r.uv[v.idx()] - m.position(v).head<2>()).norm());
    }
    EXPECT_LT(err, 1e-9) << static_cast<int>(w);
  }
  const EmbeddingResult u = embed_disk(m, b, uv, with(EmbeddingWeights::kUniform));
  double err = 0.0;
  for (Vertex v : m.vertices())
    err = std::max(err, (u.uv[v.idx()] - m.position(v).head<2>()).norm());
  EXPECT_GT(err, 1e-3) << "uniform weights ignore the geometry";
}

// Every face positive, every interior vertex strictly inside the circle.
void expect_valid_embedding(const Mesh& m, const EmbeddingResult& r, double radius) {
  EXPECT_TRUE(r.degenerate.empty());
  EXPECT_EQ(r.flipped, 0u);
  std::size_t nonpositive = 0;
  for (Face f : m.faces()) nonpositive += signed_area(r, m, f) > 0.0 ? 0 : 1;
  EXPECT_EQ(nonpositive, 0u);
  for (Vertex v : m.vertices()) {
    if (m.is_boundary(v)) continue;
    EXPECT_LT(r.uv[v.idx()].norm(), radius * (1.0 - 1e-12)) << v.idx();
  }
}

TEST(Embedding, TerrainOnACircleHasNoFlips) {
  const Mesh m = shapes::make_shape(shapes::Shape::kTerrain, 5000);
  const std::vector<Vertex> b = ccw_boundary(m);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(m, b, 1.0);
  for (EmbeddingWeights w : kAllWeights) {
    const EmbeddingResult r = embed_disk(m, b, uv, with(w));
    SCOPED_TRACE(static_cast<int>(w));
    expect_valid_embedding(m, r, 1.0);
    EXPECT_LT(r.residual, 1e-10);
    // The stretch of a valid embedding is finite.
    std::vector<std::array<Eigen::Vector3d, 3>> p;
    std::vector<std::array<Eigen::Vector2d, 3>> t;
    for (Face f : m.faces()) {
      const auto v = m.vertices(f);
      p.push_back({m.position(v[0]), m.position(v[1]), m.position(v[2])});
      t.push_back({r.uv[v[0].idx()], r.uv[v[1].idx()], r.uv[v[2].idx()]});
    }
    const param::StretchSummary s = param::stretch_summary(p, t);
    EXPECT_EQ(s.flipped, 0u);
    EXPECT_GE(s.l2, 1.0);
    EXPECT_GT(s.efficiency, 0.0);
  }
}

TEST(Embedding, HemisphereOnASquareHasNoFlips) {
  // Lift a grid onto a hemisphere-like cap; boundary on a square by arc length, with the four
  // corners at grid corners so no triangle has all three vertices on one side.
  Mesh m = shapes::grid(20, 20, 2.0, 2.0);
  for (Vertex v : m.vertices()) {
    Eigen::Vector3d& p = m.position(v);
    const double x = p.x() - 1.0, y = p.y() - 1.0;
    p.z() = std::sqrt(std::max(0.0, 2.5 - x * x - y * y));
  }
  const std::vector<Vertex> b = ccw_boundary(m);
  std::vector<Eigen::Vector2d> uv;
  for (Vertex v : b) uv.push_back(m.position(v).head<2>() * 5.0);  // the grid's own square ×5
  for (EmbeddingWeights w : kAllWeights) {
    const EmbeddingResult r = embed_disk(m, b, uv, with(w));
    EXPECT_TRUE(r.degenerate.empty());
    for (Face f : m.faces()) EXPECT_GT(signed_area(r, m, f), 0.0);
    for (Vertex v : m.vertices()) {
      if (m.is_boundary(v)) continue;
      EXPECT_GT(r.uv[v.idx()].minCoeff(), 0.0);
      EXPECT_LT(r.uv[v.idx()].maxCoeff(), 10.0);
    }
  }
}

TEST(Embedding, CrossingEdgeCollapsesAreReported) {
  // Three consecutive boundary vertices on one straight side of the polygon: if the edge
  // joining the outer two exists (a crossing edge, §5.3), their triangle collapses and must be
  // reported; otherwise every triangle keeps a positive area.
  const Mesh m = shapes::grid(1, 1);  // 4 vertices, 2 triangles, no interior vertex
  const std::vector<Vertex> b = ccw_boundary(m);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    std::vector<Eigen::Vector2d> uv(4);
    uv[k] = {0, 0};
    uv[(k + 1) % 4] = {1, 0};
    uv[(k + 2) % 4] = {2, 0};
    uv[(k + 3) % 4] = {1, 1};
    const EmbeddingResult r = embed_disk(m, b, uv);
    const bool crossing = m.find_halfedge(b[k], b[(k + 2) % 4]).is_valid();
    EXPECT_EQ(r.degenerate.size(), crossing ? 1u : 0u) << k;
    EXPECT_EQ(r.flipped, 0u);
  }
}

TEST(Embedding, NeighborDivisorKeepsTheEmbeddingValid) {
  const Mesh m = shapes::make_shape(shapes::Shape::kTerrain, 2000);
  const std::vector<Vertex> b = ccw_boundary(m);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(m, b, 2.0);
  EmbeddingOptions opt;
  opt.weights = EmbeddingWeights::kUniform;
  opt.neighbor_divisor.resize(m.num_vertices());
  for (Vertex v : m.vertices()) opt.neighbor_divisor[v.idx()] = 1.0 + (v.idx() % 7);
  const EmbeddingResult r = embed_disk(m, b, uv, opt);
  EXPECT_FALSE(r.cholesky);  // divisors break the symmetry
  expect_valid_embedding(m, r, 2.0);
  opt.neighbor_divisor[3] = 0.0;
  EXPECT_THROW(embed_disk(m, b, uv, opt), UsageError);
  opt.neighbor_divisor.pop_back();
  EXPECT_THROW(embed_disk(m, b, uv, opt), UsageError);
}

TEST(Embedding, IsDeterministic) {
  const Mesh m = shapes::make_shape(shapes::Shape::kTerrain, 3000);
  const std::vector<Vertex> b = ccw_boundary(m);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(m, b, 1.0);
  for (EmbeddingWeights w : kAllWeights) {
    const EmbeddingResult r1 = embed_disk(m, b, uv, with(w));
    const EmbeddingResult r2 = embed_disk(m, b, uv, with(w));
    ASSERT_EQ(r1.uv.size(), r2.uv.size());
    for (std::size_t i = 0; i < r1.uv.size(); ++i) ASSERT_EQ(r1.uv[i], r2.uv[i]) << i;
  }
}

TEST(Embedding, ReusedSystemSolvesAsEmbedDiskDoes) {
  // One system solved with several divisor sets (the relaxation's pattern: none first, then
  // others, then none again) gives embed_disk's result bit for bit each time, for every weight.
  const Mesh m = shapes::make_shape(shapes::Shape::kTerrain, 2000);
  const std::vector<Vertex> b = ccw_boundary(m);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(m, b, 1.5);
  std::vector<std::vector<double>> divisors(3);
  divisors[1].resize(m.num_vertices());
  for (Vertex v : m.vertices()) divisors[1][v.idx()] = 1.0 + (v.idx() % 5);
  divisors[2] = divisors[1];
  std::reverse(divisors[2].begin(), divisors[2].end());
  for (EmbeddingWeights w : kAllWeights) {
    param::detail::EmbeddingSystem system(m, b, uv, with(w));
    for (int pass = 0; pass < 2; ++pass)
      for (const std::vector<double>& d : divisors) {
        EmbeddingOptions o = with(w);
        o.neighbor_divisor = d;
        const EmbeddingResult fresh = embed_disk(m, b, uv, o);
        const EmbeddingResult reused = system.solve(d);
        ASSERT_EQ(fresh.uv.size(), reused.uv.size());
        for (std::size_t i = 0; i < fresh.uv.size(); ++i) ASSERT_EQ(fresh.uv[i], reused.uv[i]) << i;
        EXPECT_EQ(fresh.cholesky, reused.cholesky);
        EXPECT_EQ(fresh.fallback_vertices, reused.fallback_vertices);
        EXPECT_EQ(fresh.degenerate, reused.degenerate);
      }
    std::vector<double> bad = divisors[1];
    bad[7] = -1.0;
    EXPECT_THROW(system.solve(bad), UsageError);
  }
}

TEST(Embedding, ScaleInvariant) {
  // Positions and boundary scaled by 1e-4 give the same UV up to that scale.
  Mesh m = shapes::make_shape(shapes::Shape::kTerrain, 2000);
  const std::vector<Vertex> b = ccw_boundary(m);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(m, b, 1.0);
  const EmbeddingResult r1 = embed_disk(m, b, uv);
  for (Vertex v : m.vertices()) m.position(v) *= 1e-4;
  std::vector<Eigen::Vector2d> uv_small;
  for (const auto& q : uv) uv_small.push_back(q * 1e-4);
  const EmbeddingResult r2 = embed_disk(m, b, uv_small);
  for (std::size_t i = 0; i < r1.uv.size(); ++i) {
    EXPECT_NEAR((r1.uv[i] - r2.uv[i] * 1e4).norm(), 0.0, 1e-9);
  }
  EXPECT_TRUE(r2.degenerate.empty());
}

TEST(Embedding, BadArgumentsThrowUsageError) {
  const Mesh m = shapes::grid(4, 4);
  const std::vector<Vertex> b = ccw_boundary(m);
  std::vector<Eigen::Vector2d> uv;
  for (Vertex v : b) uv.push_back(m.position(v).head<2>());
  ASSERT_NO_THROW(embed_disk(m, b, uv));

  // Sizes differ.
  std::vector<Eigen::Vector2d> short_uv(uv.begin(), uv.end() - 1);
  EXPECT_THROW(embed_disk(m, b, short_uv), UsageError);
  // A boundary vertex missing.
  std::vector<Vertex> missing(b.begin(), b.end() - 1);
  EXPECT_THROW(embed_disk(m, missing, short_uv), UsageError);
  // Duplicated.
  std::vector<Vertex> dup = b;
  dup[2] = dup[0];
  EXPECT_THROW(embed_disk(m, dup, uv), UsageError);
  // Out of range, and an interior vertex in the list.
  std::vector<Vertex> bad = b;
  bad[1] = Vertex(static_cast<Index>(m.num_vertices()));
  EXPECT_THROW(embed_disk(m, bad, uv), UsageError);
  bad[1] = Vertex(6);  // (1, 1): interior of the 4×4 grid
  EXPECT_THROW(embed_disk(m, bad, uv), UsageError);
  // Clockwise order, or a shuffled loop.
  std::vector<Vertex> cw(b.rbegin(), b.rend());
  std::vector<Eigen::Vector2d> cw_uv(uv.rbegin(), uv.rend());
  EXPECT_THROW(embed_disk(m, cw, cw_uv), UsageError);
  std::vector<Vertex> swapped = b;
  std::swap(swapped[1], swapped[2]);
  EXPECT_THROW(embed_disk(m, swapped, uv), UsageError);
  // The loop rotated is fine.
  std::vector<Vertex> rot(b.begin() + 3, b.end());
  rot.insert(rot.end(), b.begin(), b.begin() + 3);
  std::vector<Eigen::Vector2d> rot_uv(uv.begin() + 3, uv.end());
  rot_uv.insert(rot_uv.end(), uv.begin(), uv.begin() + 3);
  EXPECT_NO_THROW(embed_disk(m, rot, rot_uv));
  // Non-convex, clockwise, or non-finite polygon.
  std::vector<Eigen::Vector2d> dent = uv;
  dent[1] = 0.5 * (uv[1] + Eigen::Vector2d(0.5, 0.5));
  EXPECT_THROW(embed_disk(m, b, dent), UsageError);
  EmbeddingOptions unchecked;
  unchecked.require_convex_boundary = false;
  EXPECT_NO_THROW(embed_disk(m, b, dent, unchecked));
  std::vector<Eigen::Vector2d> mirrored = uv;
  for (auto& q : mirrored) q.x() = -q.x();
  EXPECT_THROW(embed_disk(m, b, mirrored), UsageError);
  std::vector<Eigen::Vector2d> nan_uv = uv;
  nan_uv[0].x() = std::nan("");
  EXPECT_THROW(embed_disk(m, b, nan_uv), UsageError);
  std::vector<Eigen::Vector2d> repeated = uv;
  repeated[1] = repeated[0];
  EXPECT_THROW(embed_disk(m, b, repeated), UsageError);
  // Too few boundary vertices, an empty mesh.
  EXPECT_THROW(embed_disk(m, std::span(b).first(2), std::span(uv).first(2)), UsageError);
  EXPECT_THROW(embed_disk(Mesh(), {}, {}), UsageError);
}

TEST(Embedding, InaccurateSolveThrowsMethodError) {
  // No solve meets a residual bound of 1e-300 on a curved disk: the check must fire.
  const Mesh m = shapes::make_shape(shapes::Shape::kTerrain, 1000);
  const std::vector<Vertex> b = ccw_boundary(m);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(m, b, 1.0);
  EmbeddingOptions opt;
  opt.max_relative_residual = 1e-300;
  EXPECT_THROW(embed_disk(m, b, uv, opt), MethodError);
  opt.max_relative_residual = 0.0;  // disabled
  EXPECT_NO_THROW(embed_disk(m, b, uv, opt));
}

TEST(Embedding, NonDisksThrowUsageError) {
  // A cylinder has two boundary loops: giving one of them is not the whole boundary.
  const Mesh cyl = shapes::cylinder(8, 3);
  const auto loops = mesh::boundary_loops(cyl);
  ASSERT_EQ(loops.size(), 2u);
  std::vector<Vertex> b;
  for (Halfedge h : loops[0]) b.push_back(cyl.from_vertex(h));
  std::reverse(b.begin(), b.end());
  std::vector<Eigen::Vector2d> uv;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double a =
        2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(b.size());
    uv.emplace_back(std::cos(a), std::sin(a));
  }
  EXPECT_THROW(embed_disk(cyl, b, uv), UsageError);
}

TEST(Embedding, LargeBumpyDiskHasNoDegenerateFace) {
  // 100 489 vertices; a tenth of that under ASan, where the factorization is very slow.
  const std::size_t n = RECTATLAS_TEST_ASAN ? 100 : 316;
  const Mesh m = shapes::grid(n, n);
  Mesh bumpy = m;
  for (Vertex v : bumpy.vertices()) {
    Eigen::Vector3d& p = bumpy.position(v);
    p.z() = 0.1 * std::sin(9.0 * p.x()) * std::cos(7.0 * p.y());
  }
  const std::vector<Vertex> b = ccw_boundary(bumpy);
  const std::vector<Eigen::Vector2d> uv = circle_by_arc_length(bumpy, b, 1.0);
  for (EmbeddingWeights w : kAllWeights) {
    const EmbeddingResult r = embed_disk(bumpy, b, uv, with(w));
    EXPECT_TRUE(r.degenerate.empty());
    RecordProperty("seconds_" + std::to_string(static_cast<int>(w)), std::to_string(r.seconds));
    std::printf("[ timing   ] %zu vertices, weights %d: %.3f s (%zu non-zeros)\n",
                bumpy.num_vertices(), static_cast<int>(w), r.seconds, r.nonzeros);
  }
}

}  // namespace
}  // namespace rectatlas
