#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/geometry2d.h>

#include <fmt/format.h>

#include <cmath>

#include "chart/loop_walk.h"

namespace rectatlas::chart {
namespace {

// Offset counter-clockwise from the lower-left corner of a point on side `side` (0 bottom,
// 1 right, 2 top, 3 left), and its distance from that side's line.
double side_offset(const Eigen::Vector2d& u, int side, double w, double h, double& off_line) {
  switch (side) {
    case 0:
      off_line = std::abs(u.y());
      return u.x();
    case 1:
      off_line = std::abs(u.x() - w);
      return w + u.y();
    case 2:
      off_line = std::abs(u.y() - h);
      return w + h + (w - u.x());
    default:
      off_line = std::abs(u.x());
      return 2.0 * w + h + (h - u.y());
  }
}

// The side a step lies on: the one whose line holds both ends of its first edge.
int side_of_edge(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double w, double h,
                 double tol) {
  const auto on = [&](const Eigen::Vector2d& u, int s) {
    double d = 0.0;
    side_offset(u, s, w, h, d);
    return d <= tol;
  };
  for (int s = 0; s < 4; ++s)
    if (on(a, s) && on(b, s)) return s;
  return -1;
}

}  // namespace

std::string check_chart_set(const ChartSet& cs) {
  const Mesh& mesh = cs.mesh;
  const cluster::Clustering& c = cs.clustering;
  const std::size_t charts = cs.rectangles.size();
  if (c.face_cluster.size() != mesh.num_faces() || cs.corner_uv.size() != mesh.num_faces() ||
      cs.borders.loops.size() != charts || c.clusters.size() != charts)
    return "sizes of the mesh, clustering, rectangles and UVs differ";
  std::vector<std::size_t> count(charts, 0);
  for (Face f : mesh.faces()) {
    const Index k = c.face_cluster[f.idx()];
    if (k >= charts) return fmt::format("face {} is in no chart", f.idx());
    ++count[k];
    const auto& u = cs.corner_uv[f.idx()];
    const double w = static_cast<double>(cs.rectangles[k].width);
    const double h = static_cast<double>(cs.rectangles[k].height);
    const double tol = 1e-9 * std::max(w, h);
    const double a2 = mesh::orient2(u[0], u[1], u[2]);
    if (!(a2 > 0.0))
      return fmt::format("face {} (chart {}) has UV area {:.3g}", f.idx(), k, a2 / 2);
    for (const auto& x : u)
      if (!(x.x() >= -tol && x.x() <= w + tol && x.y() >= -tol && x.y() <= h + tol))
        return fmt::format("face {} (chart {}) leaves its {}x{} rectangle at ({}, {})", f.idx(), k,
                           w, h, x.x(), x.y());
  }
  for (Index k = 0; k < charts; ++k)
    if (count[k] != c.clusters[k].faces.size())
      return fmt::format("chart {} lists {} faces but {} faces name it", k,
                         c.clusters[k].faces.size(), count[k]);

  const auto uv_of = [&](Halfedge out) {
    const Face f = mesh.face(out);
    return cs.corner_uv[f.idx()][mesh.corner_index(f, mesh.from_vertex(out))];
  };
  // Corners at the rectangle's corners.
  for (Index k = 0; k < charts; ++k) {
    const ChartRectangle& r = cs.rectangles[k];
    const Eigen::Vector2d want[4] = {{0.0, 0.0},
                                     {double(r.width), 0.0},
                                     {double(r.width), double(r.height)},
                                     {0.0, double(r.height)}};
    const auto& loop = cs.borders.loops[k];
    for (int q = 0; q < 4; ++q) {
      const LoopStep& st = loop[r.corner_step[q]];
      const Segment& s = cs.borders.segments[st.segment];
      const Halfedge out = st.reversed ? mesh.opposite(s.halfedges.back()) : s.halfedges.front();
      if ((uv_of(out) - want[q]).norm() > 1e-9 * std::max(r.width, r.height))
        return fmt::format("chart {}: corner {} is not at the rectangle's corner", k, q);
    }
  }
  // Every segment side on one rectangle side, at whole texels at its ends, and both sides of a
  // shared segment at mirrored offsets: offset_a + offset_b is the same integer all along.
  for (Index si = 0; si < cs.borders.segments.size(); ++si) {
    const Segment& s = cs.borders.segments[si];
    const std::size_t n = s.halfedges.size();
    std::vector<double> off[2];
    for (int side = 0; side < 2; ++side) {
      const Index k = side == 0 ? s.chart : s.other_chart;
      if (k == kInvalidIndex) continue;
      const double w = static_cast<double>(cs.rectangles[k].width);
      const double h = static_cast<double>(cs.rectangles[k].height);
      const double tol = 1e-7 * std::max(w, h);
      // UV of the n + 1 vertices in stored order, from the faces of this side along the segment.
      std::vector<Eigen::Vector2d> u(n + 1);
      for (std::size_t j = 0; j < n; ++j) {
        const Halfedge hw = side == 0 ? s.halfedges[j] : mesh.opposite(s.halfedges[j]);
        const Face f = mesh.face(hw);
        const auto& fu = cs.corner_uv[f.idx()];
        const Eigen::Vector2d from = fu[mesh.corner_index(f, mesh.from_vertex(hw))];
        const Eigen::Vector2d to = fu[mesh.corner_index(f, mesh.to_vertex(hw))];
        if (side == 0) {
          u[j] = from;
          u[j + 1] = to;
        } else {
          u[j + 1] = from;
          u[j] = to;
        }
      }
      const int rs = side_of_edge(u[0], u[1], w, h, tol);
      if (rs < 0) return fmt::format("segment {}: chart {} does not hold it on one side", si, k);
      off[side].resize(n + 1);
      for (std::size_t j = 0; j <= n; ++j) {
        double d = 0.0;
        off[side][j] = side_offset(u[j], rs, w, h, d);
        if (d > tol)
          return fmt::format("segment {}: vertex {} leaves side {} of chart {}", si, j, rs, k);
      }
      for (std::size_t j : {std::size_t{0}, n})
        if (std::abs(off[side][j] - std::round(off[side][j])) > tol)
          return fmt::format("segment {}: end {} is not at a whole texel in chart {}", si, j, k);
    }
    if (s.other_chart == kInvalidIndex) continue;
    const double sum = off[0][0] + off[1][0];
    // At a rectangle's lower-left corner the offset may read 0 or the perimeter.
    const auto perimeter = [&](Index k) {
      return 2.0 * static_cast<double>(cs.rectangles[k].width + cs.rectangles[k].height);
    };
    const double pa = perimeter(s.chart), pb = perimeter(s.other_chart);
    for (std::size_t j = 0; j <= n; ++j) {
      double d = std::abs(off[0][j] + off[1][j] - sum);
      d = std::min({d, std::abs(d - pa), std::abs(d - pb)});
      if (d > 1e-6)
        return fmt::format("segment {}: vertex {} sits {:.3g} texels apart in charts {} and {}", si,
                           j, d, s.chart, s.other_chart);
    }
  }
  return {};
}

}  // namespace rectatlas::chart
