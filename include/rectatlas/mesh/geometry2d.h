#pragma once
//! \file geometry2d.h
//! \brief Plane geometry of the charts' UV domain: the 2D cross product, orientation, and the part
//! of a horizontal line that a triangle covers (for scan conversion).

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

namespace rectatlas::mesh {

//! The z component of a × b (the 2D cross product): |a| |b| sin of the angle from a to b,
//! positive when b is counter-clockwise of a.
inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

//! Twice the signed area of triangle (a, b, c): positive when it turns counter-clockwise, zero
//! when the three are collinear. The same bits as cross2(b - a, c - a).
inline double orient2(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  return cross2(b - a, c - a);
}

}  // namespace rectatlas::mesh

namespace rectatlas::detail {

// The rasterizers test only the samples of a row that can lie in the triangle instead of its
// whole bounding box: a sliver across a chart has the chart's bounding box, and a fan of n of
// them cost n × the chart.

//! The x-range [lo, hi] where the line at height y crosses triangle t, with y first clamped into
//! the triangle's y-range (a row admitted by a tolerance gets the nearest tip or edge). Callers
//! widen it by a sample or so for round-off.
inline std::pair<double, double> triangle_row_span(const std::array<Eigen::Vector2d, 3>& t,
                                                   double y) {
  y = std::clamp(y, std::min({t[0].y(), t[1].y(), t[2].y()}),
                 std::max({t[0].y(), t[1].y(), t[2].y()}));
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = t[k];
    const Eigen::Vector2d& b = t[(k + 1) % 3];
    if (y < std::min(a.y(), b.y()) || y > std::max(a.y(), b.y())) continue;
    if (a.y() == b.y()) {
      lo = std::min({lo, a.x(), b.x()});
      hi = std::max({hi, a.x(), b.x()});
      continue;
    }
    const double x = a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return {lo, hi};
}

}  // namespace rectatlas::detail
