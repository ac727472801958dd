// Geodesic paths by steepest descent of the distance on the chart grids
// (include/rectatlas/pde/geodesics.h).

#include <rectatlas/mesh/error.h>
#include <rectatlas/pde/geodesics.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "geodesic_support.h"

namespace rectatlas::pde {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// The bilinear interpolant of the distance and positions in the texel cell holding (u, v).
struct CellSample {
  double d = 0.0;
  Vector2d grad;  // ∂d/∂u, ∂d/∂v
  Vector3d x, xu, xv;
  bool finite = false;
};

CellSample sample_cell(const ChartGrids& g, const ChartField<double>& f, Index k,
                       const Vector2d& uv) {
  const GridLayout& l = *g.layout;
  const auto i =
      std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(uv.x())), 0, l.width[k] - 1);
  const auto j =
      std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(uv.y())), 0, l.height[k] - 1);
  const double a = uv.x() - static_cast<double>(i), b = uv.y() - static_cast<double>(j);
  const double d00 = f.at(k, i, j), d10 = f.at(k, i + 1, j), d01 = f.at(k, i, j + 1),
               d11 = f.at(k, i + 1, j + 1);
  const Vector3d &x00 = g.positions.at(k, i, j), &x10 = g.positions.at(k, i + 1, j),
                 &x01 = g.positions.at(k, i, j + 1), &x11 = g.positions.at(k, i + 1, j + 1);
  CellSample s;
  s.finite = std::isfinite(d00 + d10 + d01 + d11);
  s.d = (1 - a) * (1 - b) * d00 + a * (1 - b) * d10 + (1 - a) * b * d01 + a * b * d11;
  s.grad = {(1 - b) * (d10 - d00) + b * (d11 - d01), (1 - a) * (d01 - d00) + a * (d11 - d10)};
  s.x = (1 - a) * (1 - b) * x00 + a * (1 - b) * x10 + (1 - a) * b * x01 + a * b * x11;
  s.xu = (1 - b) * (x10 - x00) + b * (x11 - x01);
  s.xv = (1 - a) * (x01 - x00) + a * (x11 - x10);
  return s;
}

// Moves a point that left chart k's rectangle across the side run it left through onto the
// neighbour's frame (the run's frame change, a lattice isometry, applied to real coordinates);
// at the mesh boundary it is held on the side, so the descent slides along it.
void cross(const ChartGrids& g, Index& k, Vector2d& uv) {
  const chart::ChartRectangle& r = g.topology.rectangles[k];
  const double w = static_cast<double>(r.width), h = static_cast<double>(r.height);
  const double out_left = -uv.x(), out_right = uv.x() - w, out_bottom = -uv.y(),
               out_top = uv.y() - h;
  const double worst = std::max({out_left, out_right, out_bottom, out_top});
  if (!(worst > 0.0)) return;
  chart::Side side = chart::Side::kLeft;
  double along = uv.y();
  if (worst == out_right) {
    side = chart::Side::kRight;
  } else if (worst == out_bottom) {
    side = chart::Side::kBottom;
    along = uv.x();
  } else if (worst == out_top) {
    side = chart::Side::kTop;
    along = uv.x();
  }
  const SideRun* run = nullptr;
  for (const SideRun& sr : g.topology.runs[k])
    if (sr.run.side == side && along >= static_cast<double>(sr.run.begin) &&
        along <= static_cast<double>(sr.run.begin + sr.run.texels)) {
      run = &sr;
      break;
    }
  const auto clamp_into = [&](Index c) {
    const chart::ChartRectangle& rc = g.topology.rectangles[c];
    uv = {std::clamp(uv.x(), 0.0, static_cast<double>(rc.width)),
          std::clamp(uv.y(), 0.0, static_cast<double>(rc.height))};
  };
  if (run == nullptr || run->run.neighbour == kInvalidIndex) {
    clamp_into(k);
    return;
  }
  Vector2d p = uv;
  for (int t = 0; t < run->to_neighbour.turns; ++t) p = Vector2d(-p.y(), p.x());
  uv = p + Vector2d(static_cast<double>(run->to_neighbour.offset[0]),
                    static_cast<double>(run->to_neighbour.offset[1]));
  k = run->run.neighbour;
  clamp_into(k);
}

}  // namespace

GeodesicPath geodesic_path(const ChartGrids& g, const chart::ChartSet& charts,
                           const GeodesicResult& result, const GeodesicSource& from,
                           const GeodesicPathOptions& options) {
  if (result.distance.size() != g.topology.num_samples() || result.field.layout != g.layout)
    throw UsageError("geodesic path: the distance is not of these grids");
  if (!(options.step > 0.0 && options.step <= 1.0))
    throw UsageError("geodesic path: step outside (0, 1] texels");
  const detail::Located at = detail::locate(g, charts, from, "geodesic path");
  GeodesicPath path;
  path.points.push_back(at.point);
  std::size_t limit = options.max_steps;
  if (limit == 0) {
    limit = 1000;
    for (const chart::ChartRectangle& r : g.topology.rectangles)
      limit += 8 * static_cast<std::size_t>(r.width + r.height);
  }
  Index k = at.chart;
  Vector2d uv = at.uv;
  double best = std::numeric_limits<double>::infinity();
  std::size_t stalled = 0;
  for (std::size_t step = 0; step < limit; ++step) {
    const CellSample s = sample_cell(g, result.field, k, uv);
    if (!s.finite) break;
    const double texel = std::sqrt(std::max(s.xu.squaredNorm(), s.xv.squaredNorm()));
    // Within a step or two of the source the distance is its straight-line distance (the march
    // starts from it there): the path ends at the source.
    if (s.d <= 2.0 * options.step * texel + 1e-300) {
      path.reached = true;
      break;
    }
    if (s.d < best - 1e-12 * s.d) {
      best = s.d;
      stalled = 0;
    } else if (++stalled > 64) {
      break;  // circling a minimum that is no source (a cut locus corner, a degenerate cell)
    }
    Eigen::Matrix2d metric;
    metric << s.xu.squaredNorm(), s.xu.dot(s.xv), s.xu.dot(s.xv), s.xv.squaredNorm();
    Vector2d dir = -metric.inverse() * s.grad;
    if (!dir.allFinite() || dir.isZero()) dir = -s.grad;
    const double size = dir.cwiseAbs().maxCoeff();
    if (!(size > 0.0)) break;
    uv += dir * (options.step / size);
    cross(g, k, uv);
    path.points.push_back(sample_cell(g, result.field, k, uv).x);
  }
  if (path.reached && !result.source_points.empty()) {
    // The source nearest the last point closes the path.
    const Vector3d& last = path.points.back();
    std::size_t nearest = 0;
    for (std::size_t n = 1; n < result.source_points.size(); ++n)
      if ((result.source_points[n] - last).squaredNorm() <
          (result.source_points[nearest] - last).squaredNorm())
        nearest = n;
    path.points.push_back(result.source_points[nearest]);
  }
  for (std::size_t n = 1; n < path.points.size(); ++n)
    path.length += (path.points[n] - path.points[n - 1]).norm();
  return path;
}

}  // namespace rectatlas::pde
