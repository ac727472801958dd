#pragma once
//! \file atlas.h
//! \brief Packing the charts' sample blocks into one atlas (or one texture per chart), the
//! atlas texture coordinates of the texel convention (docs/architecture.md), and the quality
//! metrics of invariant 5.
//!
//! A chart of w × h texels owns the (w+1) × (h+1) block of samples (i, j), 0 ≤ i ≤ w,
//! 0 ≤ j ≤ h; placed at (x, y) its sample (i, j) is pixel (x+i, y+j), whose centre is UV
//! ((x+i+0.5)/W, (y+j+0.5)/H), origin at the lower left.

#include <rectatlas/chart/chart.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rectatlas::atlas {

//! How pack() lays the charts out. Every field has a default; pack() throws UsageError on
//! values outside the ranges given.
struct PackOptions {
  //! Empty texels kept between blocks and between a block and the texture's edge (0: blocks
  //! touch each other and the edge). 0 .. 2^24.
  int gutter = 0;
  //! Blocks may be turned a quarter turn (Placement::rotated) where that packs tighter.
  bool allow_rotation = true;
  //! W == H.
  bool square = false;
  //! W and H are powers of two. Beside tight layouts rounded up, the power-of-two sizes below
  //! them are tried as bins, so the blocks may spread over a whole rounded texture.
  bool power_of_two = false;
  //! Free aspect: max(W, H) ≤ max_aspect · min(W, H); a finite number ≥ 1. Ignored when
  //! square.
  double max_aspect = 2.0;
  //! One texture per chart instead of one atlas: chart k alone on texture k, at (gutter,
  //! gutter), never rotated, the texture (w+1+2·gutter) × (h+1+2·gutter) samples — squared
  //! and rounded up to powers of two as `square` and `power_of_two` ask; max_aspect and
  //! allow_rotation do not apply. The paper's "PE = 100%" case (§6); see Metrics.
  bool per_chart = false;
};

//! Where a chart's block sits. Unrotated, its sample (i, j) is pixel (x + i, y + j) of its
//! texture and the block is (w+1) × (h+1) pixels; rotated a quarter turn counter-clockwise,
//! sample (i, j) is pixel (x + h − j, y + i) and the block is (h+1) × (w+1). The chart's own
//! texel coordinates, sides and border offsets (w × h, lower-left corner first) never change
//! with the rotation.
struct Placement {
  std::int64_t x = 0;
  std::int64_t y = 0;
  bool rotated = false;
  std::size_t texture = 0;  //!< index into Atlas::textures (always 0 in a single atlas)
};

//! The atlas pixel position of chart texel coordinates t (integer t: a sample), before the
//! half-pixel shift to its centre.
inline Eigen::Vector2d atlas_position(const Placement& p, const chart::ChartRectangle& r,
                                      const Eigen::Vector2d& t) {
  const double x = static_cast<double>(p.x), y = static_cast<double>(p.y);
  if (!p.rotated) return {x + t.x(), y + t.y()};
  return {x + static_cast<double>(r.height) - t.y(), y + t.x()};
}

//! atlas_position() of sample (i, j), 0 ≤ i ≤ w, 0 ≤ j ≤ h, in integers: its atlas pixel.
inline std::array<std::int64_t, 2> atlas_pixel(const Placement& p, const chart::ChartRectangle& r,
                                               std::int64_t i, std::int64_t j) {
  if (!p.rotated) return {p.x + i, p.y + j};
  return {p.x + r.height - j, p.y + i};
}

//! The block's size in atlas pixels: (w+1) × (h+1), or (h+1) × (w+1) rotated.
inline std::array<std::int64_t, 2> block_size(const Placement& p, const chart::ChartRectangle& r) {
  return p.rotated ? std::array<std::int64_t, 2>{r.height + 1, r.width + 1}
                   : std::array<std::int64_t, 2>{r.width + 1, r.height + 1};
}

struct TextureSize {
  std::int64_t width = 0;   //!< pixels
  std::int64_t height = 0;  //!< pixels
};

//! Charts placed on one or more textures. pack() gives a single atlas (one texture of
//! width × height) or, with PackOptions::per_chart, one texture per chart.
struct Atlas {
  //! A single atlas: its W × H. One texture per chart: the largest texture width and the
  //! largest texture height, i.e. the smallest size every texture fits in.
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::vector<Placement> charts;  //!< per chart
  //! The textures' sizes: one, width × height, for a single atlas; one per chart in per_chart
  //! mode. Left empty (an Atlas put together by hand), it is read as one texture of
  //! width × height.
  std::vector<TextureSize> textures;
  double seconds = 0.0;
};

//! The size of the texture a chart is placed on (texture_size(a, a.charts[k]) for chart k).
TextureSize texture_size(const Atlas& atlas, const Placement& placement);

//! Packs the charts' sample blocks, (w+1) × (h+1) samples each, into one atlas of small W·H
//! (or, with options.per_chart, one texture per chart). Best-fit skyline strips (Burke, Kendall
//! and Whitwell 2004) of many widths, in five variants (how much a flatter skyline may cost
//! over the best fit), with the highest block moved lower at the end; each layout's bounding
//! box, squared, rounded up to powers of two or padded to max_aspect as the options ask, is a
//! candidate and the smallest wins (of equal ones, the one with fewer charts turned). With
//! square or power_of_two, smaller sizes are then tried as bins, by strips and by MaxRects
//! (Jylänki 2010). Deterministic: the same rectangles and options give the same atlas. Its cost:
//! BENCHMARKS.md, "Packing".
//! \throws UsageError when a rectangle side is outside 1 .. 2^24, the gutter outside
//! 0 .. 2^24, or max_aspect below 1 or not finite.
Atlas pack(const std::vector<chart::ChartRectangle>& rectangles, const PackOptions& options = {});

//! The textures of an atlas laid out side by side in one texture (packed without rotation, one
//! empty texel apart), each chart where its texture went: what the pictures draw in per_chart
//! mode. An atlas with a single texture comes back as it is.
Atlas side_by_side(const Atlas& atlas);

//! Invariant 4: every block inside its texture, no two on the same texture overlapping, the
//! textures non-empty and width × height as Atlas says. Empty when it holds, else what is wrong.
std::string check_atlas(const std::vector<chart::ChartRectangle>& rectangles, const Atlas& atlas);

//! Per face, the atlas UV of vertices(f)[k]: its atlas_position() plus half a pixel, over the
//! size of its chart's texture (W × H for a single atlas).
std::vector<std::array<Eigen::Vector2d, 3>> atlas_uv(const chart::ChartSet& charts,
                                                     const Atlas& atlas);

//! Invariant 5 of docs/architecture.md (Sander et al. 2001).
struct Metrics {
  double stretch_efficiency = 0.0;  //!< SE = 1 / L2², UV area scaled to surface area
  //! PE = Σ w·h / Σ texture areas: Σ w·h / (W·H) for a single atlas. With one texture per
  //! chart (and no gutter, squaring or rounding) Σ w·h / Σ (w+1)(h+1): the paper's "100%"
  //! less the extra row and column of samples a w × h chart has.
  double packing_efficiency = 0.0;
  double texture_efficiency = 0.0;  //!< TE = SE · PE
  double l2_stretch = 0.0;          //!< mesh L2 stretch
  double max_stretch = 0.0;         //!< largest per-face L∞ stretch (same normalization)
};

Metrics metrics(const chart::ChartSet& charts, const Atlas& atlas);

}  // namespace rectatlas::atlas
