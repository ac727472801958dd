#pragma once
// Texel-lattice helpers of the pde layer: quarter turns, sides by index and positions on a
// chart's boundary loop (counter-clockwise from the lower-left corner: bottom, right, top, left).

#include <rectatlas/chart/border_table.h>
#include <rectatlas/pde/topology.h>

#include <cstdint>
#include <utility>

namespace rectatlas::pde {

//! p turned by `turns` quarter turns counter-clockwise: a Texel, or a real 2-vector (a point or a
//! tangent vector's texel-frame components).
template <class V>
V rotate(const V& p, int turns) {
  switch (turns & 3) {
    case 1:
      return {-p[1], p[0]};
    case 2:
      return {-p[0], -p[1]};
    case 3:
      return {p[1], -p[0]};
    default:
      return p;
  }
}

//! 0 bottom, 1 right, 2 top, 3 left.
inline int side_index(chart::Side s) { return static_cast<int>(s); }

inline std::int64_t side_length(chart::Side s, const chart::ChartRectangle& r) {
  return side_index(s) % 2 == 0 ? r.width : r.height;
}

inline Texel loop_point(std::int64_t p, const chart::ChartRectangle& r) {
  const std::int64_t w = r.width, h = r.height;
  if (p <= w) return {p, 0};
  if (p <= w + h) return {w, p - w};
  if (p <= 2 * w + h) return {w - (p - w - h), h};
  return {0, h - (p - 2 * w - h)};
}

//! The loop position of a texel on the rectangle's boundary.
inline std::int64_t loop_position(const Texel& t, const chart::ChartRectangle& r) {
  const std::int64_t w = r.width, h = r.height;
  if (t[1] == 0) return t[0];
  if (t[0] == w) return w + t[1];
  if (t[1] == h) return w + h + (w - t[0]);
  return 2 * w + h + (h - t[1]);
}

inline bool is_corner(std::int64_t p, const chart::ChartRectangle& r) {
  return p == 0 || p == r.width || p == r.width + r.height || p == 2 * r.width + r.height;
}

//! The side of the loop step from p to p + 1 and the lower of its two positions along that
//! side's axis (i on bottom and top, j on left and right).
inline std::pair<int, std::int64_t> loop_step(std::int64_t p, const chart::ChartRectangle& r) {
  const std::int64_t w = r.width, h = r.height;
  if (p < w) return {0, p};
  if (p < w + h) return {1, p - w};
  if (p < 2 * w + h) return {2, w - (p - w - h) - 1};
  return {3, h - (p - 2 * w - h) - 1};
}

}  // namespace rectatlas::pde
