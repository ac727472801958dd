#pragma once
//! \file atlas.h
//! \brief Packing the charts' sample blocks into one atlas, the atlas texture coordinates of
//! DESIGN.md's texel convention, and the quality metrics of invariant 5.
//!
//! A chart of w × h texels owns the (w+1) × (h+1) block of samples (i, j), 0 ≤ i ≤ w,
//! 0 ≤ j ≤ h; placed at (x, y) its sample (i, j) is pixel (x+i, y+j), whose centre is UV
//! ((x+i+0.5)/W, (y+j+0.5)/H), origin at the lower left.

#include <rectatlas/chart.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rectatlas::atlas {

struct PackOptions {
  //! Empty texels kept between blocks and around the atlas edge (0: blocks touch).
  int gutter = 0;
};

//! Where a chart's block sits. Unrotated, its sample (i, j) is atlas pixel (x + i, y + j) and
//! the block is (w+1) × (h+1) pixels; rotated a quarter turn counter-clockwise, sample (i, j) is
//! pixel (x + h − j, y + i) and the block is (h+1) × (w+1). The chart's own texel coordinates,
//! sides and border offsets (w × h, lower-left corner first) never change with the rotation.
struct Placement {
  std::int64_t x = 0;
  std::int64_t y = 0;
  bool rotated = false;
};

//! The atlas pixel position of chart texel coordinates t (integer t: a sample), before the
//! half-pixel shift to its centre.
inline Eigen::Vector2d atlas_position(const Placement& p, const chart::ChartRectangle& r,
                                      const Eigen::Vector2d& t) {
  const double x = static_cast<double>(p.x), y = static_cast<double>(p.y);
  if (!p.rotated) return {x + t.x(), y + t.y()};
  return {x + static_cast<double>(r.height) - t.y(), y + t.x()};
}

//! The block's size in atlas pixels: (w+1) × (h+1), or (h+1) × (w+1) rotated.
inline std::array<std::int64_t, 2> block_size(const Placement& p, const chart::ChartRectangle& r) {
  return p.rotated ? std::array<std::int64_t, 2>{r.height + 1, r.width + 1}
                   : std::array<std::int64_t, 2>{r.width + 1, r.height + 1};
}

struct Atlas {
  std::int64_t width = 0;   //!< W, pixels
  std::int64_t height = 0;  //!< H, pixels
  std::vector<Placement> charts;  //!< per chart
  double seconds = 0.0;
};

//! Shelf packing (the packing issue improves it): blocks sorted by height, tallest first, laid
//! left to right on shelves of the tallest block's height; the shelf width is chosen among a
//! few candidates to make W·H smallest with W and H within a factor 2. Deterministic.
//! \throws UsageError when a rectangle has w or h below 1 or the gutter is negative.
Atlas pack(const std::vector<chart::ChartRectangle>& rectangles, const PackOptions& options = {});

//! Invariant 4: every block inside the atlas, no two overlapping. Empty when it holds.
std::string check_atlas(const std::vector<chart::ChartRectangle>& rectangles, const Atlas& atlas);

//! Per face, the atlas UV of vertices(f)[k]: its atlas_position() plus half a pixel, over (W, H).
std::vector<std::array<Eigen::Vector2d, 3>> atlas_uv(const chart::ChartSet& charts,
                                                      const Atlas& atlas);

//! DESIGN.md invariant 5 (Sander et al. 2001).
struct Metrics {
  double stretch_efficiency = 0.0;  //!< SE = 1 / L2², UV area scaled to surface area
  double packing_efficiency = 0.0;  //!< PE = Σ w·h / (W·H)
  double texture_efficiency = 0.0;  //!< TE = SE · PE
  double l2_stretch = 0.0;          //!< mesh L2 stretch
  double max_stretch = 0.0;         //!< largest per-face L∞ stretch (same normalization)
};

Metrics metrics(const chart::ChartSet& charts, const Atlas& atlas);

}  // namespace rectatlas::atlas
