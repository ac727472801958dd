#include <rectatlas/chart/corners.h>
#include <rectatlas/chart/embed.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <utility>

#include "chart/loop_fit.h"
#include "chart/loop_walk.h"

namespace rectatlas {
namespace {

struct Placed {
  Mesh mesh;  // corner placement may insert vertices
  cluster::Clustering clustering;
  chart::Borders borders;
  chart::CornerResult corners;
};

Placed place(const Mesh& input, double gamma, const cluster::ClusterOptions& options = {}) {
  Placed p{input, cluster::cluster(input, options), {}, {}};
  p.borders = chart::find_borders(p.mesh, p.clustering);
  chart::assign_texel_lengths(p.borders, gamma);
  p.corners = chart::place_corners(p.mesh, p.clustering, p.borders);
  return p;
}

// What must hold after corner placement, vertices inserted or not.
void expect_valid(const Placed& p, const Mesh& input) {
  EXPECT_EQ(chart::check_corners(p.borders, p.corners), "");
  EXPECT_EQ(chart::check_borders(p.mesh, p.clustering, p.borders), "");
  EXPECT_EQ(cluster::check_clustering(p.mesh, p.clustering), "");
  EXPECT_EQ(p.mesh.check_invariants(), "");
  EXPECT_NEAR(mesh::total_area(p.mesh), mesh::total_area(input), 1e-9 * mesh::total_area(input))
      << "inserting vertices on edges leaves the surface as it was";
}

cluster::ClusterOptions no_cap() {
  cluster::ClusterOptions o;
  o.max_chart_radius = 0.0;
  return o;
}

TEST(ChartCorners, CubeSidesBecomeSquaresCorneredAtTheCubeCorners) {
  const Mesh mesh = shapes::cube(8);
  const Placed p = place(mesh, 4.0, no_cap());
  ASSERT_EQ(p.clustering.clusters.size(), 6U);
  ASSERT_TRUE(p.corners.ok) << p.corners.reason;
  expect_valid(p, mesh);
  EXPECT_EQ(p.borders.segments.size(), 12U) << "the cube corners are fixed already: no split";
  EXPECT_EQ(p.mesh.num_vertices(), mesh.num_vertices());
  for (const auto& r : p.corners.charts) {
    EXPECT_EQ(r.width, 8);
    EXPECT_EQ(r.height, 8);
    for (Vertex v : r.corners) EXPECT_EQ(p.mesh.position(v).cwiseAbs().minCoeff(), 1.0);
  }
}

TEST(ChartCorners, SimilarityResidualIsZeroExactlyForSimilarImages) {
  using Eigen::Vector2d;
  const std::vector<Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<double> even(4, 1.0);
  // Turned by 30°, scaled by 3 and moved: a similarity.
  const double c = std::cos(0.5235987755982988), s = std::sin(0.5235987755982988);
  std::vector<Vector2d> moved;
  for (const Vector2d& p : square)
    moved.push_back(3.0 * Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + Vector2d(5, -2));
  EXPECT_NEAR(chart::detail::similarity_residual(square, moved, even), 0.0, 1e-12);
  // The preimage undoes the similarity: the image of (0.5, 0.25) goes back to it.
  const Vector2d image = 3.0 * Vector2d(c * 0.5 - s * 0.25, s * 0.5 + c * 0.25) + Vector2d(5, -2);
  EXPECT_LT(
      (chart::detail::similarity_preimage(square, moved, even, image) - Vector2d(0.5, 0.25)).norm(),
      1e-12);
  // A 2 × 1 rectangle is not a similar image of the square; a mirror image is not either.
  const std::vector<Vector2d> wide = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const double stretched = chart::detail::similarity_residual(square, wide, even);
  EXPECT_GT(stretched, 0.05);
  EXPECT_LT(stretched, 1.0);
  const std::vector<Vector2d> mirrored = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  EXPECT_NEAR(chart::detail::similarity_residual(square, mirrored, even), 1.0, 1e-12);
  // The weights choose which points must fit: a wrong point of weight 0 costs nothing.
  std::vector<Vector2d> one_off = moved;
  one_off[2] += Vector2d(4, 4);
  EXPECT_GT(chart::detail::similarity_residual(square, one_off, even), 0.05);
  EXPECT_NEAR(chart::detail::similarity_residual(square, one_off, {1, 1, 0, 1}), 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(
      chart::detail::similarity_residual(square, std::vector<Vector2d>(4, {1, 1}), even)));
}

TEST(ChartCorners, SearchedCornersFitTheFlatteningAtLeastAsWellAsTheRule) {
  // On a bumpy shape the search takes another lower-left corner or width for some charts, and
  // only where the placed loop then fits its Phase I flattening better.
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 5000);
  const double gamma = 200.0 / std::sqrt(mesh::total_area(mesh));
  const auto fit = [&](const chart::CornerOptions& o, std::vector<double>& residuals) {
    Placed p{mesh, cluster::cluster(mesh), {}, {}};
    p.borders = chart::find_borders(p.mesh, p.clustering);
    chart::assign_texel_lengths(p.borders, gamma);
    p.corners = chart::place_corners(p.mesh, p.clustering, p.borders, o);
    EXPECT_TRUE(p.corners.ok) << p.corners.reason;
    expect_valid(p, mesh);
    std::vector<std::int64_t> widths;
    for (std::size_t k = 0; k < p.corners.charts.size(); ++k) {
      const auto& r = p.corners.charts[k];
      widths.push_back(r.width);
      // Every loop vertex, by its Phase I coordinates in the face its walked half-edge leaves
      // from, against its place on the rectangle (the loop starts at the lower-left corner now).
      std::vector<Eigen::Vector2d> from, to;
      const auto pos = chart::detail::positions(p.mesh, p.borders, static_cast<Index>(k));
      for (const auto& x : pos) {
        const Face f = p.mesh.face(x.out);
        from.push_back(p.clustering.corner_uv[f.idx()][p.mesh.corner_index(f, x.vertex)]);
        to.push_back(chart::rectangle_point(x.offset, r.width, r.height));
      }
      residuals.push_back(
          chart::detail::similarity_residual(from, to, std::vector<double>(pos.size(), 1.0)));
    }
    return widths;
  };
  std::vector<double> rule, searched;
  chart::CornerOptions paper;
  paper.lower_left_candidates = 0;
  const auto rule_widths = fit(paper, rule);
  const auto searched_widths = fit({}, searched);
  ASSERT_EQ(rule.size(), searched.size());
  std::size_t changed = 0;
  double sum_rule = 0.0, sum_searched = 0.0;
  for (std::size_t k = 0; k < rule.size(); ++k) {
    changed += rule_widths[k] != searched_widths[k] ? 1 : 0;
    sum_rule += rule[k];
    sum_searched += searched[k];
  }
  EXPECT_GT(changed, 0U) << "the search changed nothing: the test proves nothing";
  EXPECT_LT(sum_searched, sum_rule);
}

TEST(ChartCorners, CoarseStripsKeepTheirFixedVerticesAsCorners) {
  // Open cylinders one quad along: the charts are strips of long thin triangles. Where a
  // strip's four segments already make a rectangle (opposite sides of equal texels), its
  // corners are its four fixed vertices; a placement one texel off won on the residual by
  // rounding and split the long triangles with inserted corners. Which strips are exact
  // depends on where Phase I cuts them, so three cylinders are tried.
  int exact = 0;
  for (const auto& [sides, length] : {std::pair{64, 2.0}, {96, 3.0}, {128, 4.0}}) {
    const Mesh input = shapes::cylinder(sides, 1, 1.0, length);
    const Placed p = place(input, 181.6);
    ASSERT_TRUE(p.corners.ok) << p.corners.reason;
    expect_valid(p, input);
    // The loops as they were before any corner was placed.
    chart::Borders before = chart::find_borders(input, cluster::cluster(input, {}));
    chart::assign_texel_lengths(before, 181.6);
    for (Index k = 0; k < p.corners.charts.size(); ++k) {
      const auto& loop = before.loops[k];
      if (loop.size() != 4) continue;
      const auto texels = [&](int i) { return before.segments[loop[i].segment].texels; };
      if (texels(0) != texels(2) || texels(1) != texels(3)) continue;
      ++exact;
      for (const Vertex c : p.corners.charts[k].corners) {
        bool fixed = false;
        for (const chart::LoopStep& st : loop) {
          const chart::Segment& s = before.segments[st.segment];
          fixed = fixed || c == (st.reversed ? s.end : s.start);
        }
        EXPECT_TRUE(fixed) << sides << " sides, chart " << k << ": corner vertex " << c.idx()
                           << " is not fixed";
      }
    }
  }
  EXPECT_GT(exact, 0) << "no strip is exact: the test proves nothing";
}

TEST(ChartCorners, GridGetsItsOwnRectangleAndCorners) {
  const Mesh mesh = shapes::grid(12, 8, 3.0, 2.0);
  const Placed p = place(mesh, 4.0, no_cap());
  ASSERT_TRUE(p.corners.ok) << p.corners.reason;
  expect_valid(p, mesh);
  const auto& r = p.corners.charts[0];
  EXPECT_EQ(r.width + r.height, 20);
  EXPECT_EQ(std::max(r.width, r.height), 12);
  // The four corners are the grid's corners, counter-clockwise.
  for (Vertex v : r.corners) {
    const Eigen::Vector3d x = p.mesh.position(v);
    EXPECT_TRUE((x.x() == 0.0 || x.x() == 3.0) && (x.y() == 0.0 || x.y() == 2.0)) << x.transpose();
  }
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d a = p.mesh.position(r.corners[c]);
    const Eigen::Vector3d b = p.mesh.position(r.corners[(c + 1) % 4]);
    const Eigen::Vector3d m = p.mesh.position(r.corners[(c + 2) % 4]);
    EXPECT_GT((b - a).cross(m - b).z(), 0.0) << "corners run counter-clockwise";
  }
}

TEST(ChartCorners, OrganicShapeSplitsSegmentsConsistently) {
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 5000);
  const double gamma = 200.0 / std::sqrt(mesh::total_area(mesh));
  const Placed p = place(mesh, gamma);
  ASSERT_TRUE(p.corners.ok) << "chart " << p.corners.failed_chart << ": " << p.corners.reason;
  expect_valid(p, mesh);
  for (const auto& s : p.borders.segments) EXPECT_GE(s.texels, 1);
  for (std::size_t k = 0; k < p.corners.charts.size(); ++k)
    EXPECT_EQ(p.corners.charts[k].corner_step[0], 0U) << "loops start at the lower-left corner";
}

TEST(ChartCorners, OneSegmentLoopGetsAUnitSquareAndTwoTexelsAreReported) {
  // One chart, one boundary segment: assign_texel_lengths gives it 4 texels, a 1 × 1 rectangle.
  const Mesh mesh = shapes::grid(6, 4, 3.0, 2.0);
  const Placed p = place(mesh, 1e-3, no_cap());
  ASSERT_TRUE(p.corners.ok) << p.corners.reason;
  EXPECT_EQ(p.corners.charts[0].width, 1);
  EXPECT_EQ(p.corners.charts[0].height, 1);
  EXPECT_EQ(chart::check_corners(p.borders, p.corners), "");
  // Forced down to 2 texels, no rectangle fits and the caller is told so.
  Mesh m = mesh;
  cluster::Clustering c = cluster::cluster(m, no_cap());
  chart::Borders b = chart::find_borders(m, c);
  chart::assign_texel_lengths(b, 1e-3);
  ASSERT_EQ(b.segments.size(), 1U);
  b.segments[0].texels = 2;
  const chart::CornerResult r = chart::place_corners(m, c, b);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failed_chart, 0U);
  EXPECT_NE(r.reason.find("no texel"), std::string::npos) << r.reason;
  EXPECT_NE(chart::check_corners(b, r), "");
}

TEST(ChartCorners, SharedMeshesWithTheGammaRaisedUntilEveryChartFits) {
  // spot needs vertices inserted for some corners; fandisk has long straight creases.
  for (const char* name : {"spot.obj", "fandisk.obj"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + name).mesh;
    double gamma = 400.0 / std::sqrt(mesh::total_area(mesh));
    Placed p = place(mesh, gamma);
    for (int tries = 0; !p.corners.ok && tries < 5; ++tries) p = place(mesh, gamma *= 2.0);
    ASSERT_TRUE(p.corners.ok) << "chart " << p.corners.failed_chart << ": " << p.corners.reason;
    expect_valid(p, mesh);
  }
}

}  // namespace
}  // namespace rectatlas
