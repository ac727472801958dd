#pragma once
//! \file chart_border_table.h
//! \brief Which texels of which chart side meet which texels of which other side: what an image
//! kernel needs to copy halos across chart borders with no mesh at hand (Carr et al. 2006, §6).
//!
//! Coordinates are the chart's own texel grid (docs/architecture.md, "Texel convention":
//! samples (i, j), 0 ≤ i ≤ w, 0 ≤ j ≤ h), whatever the chart's placement in the atlas (atlas.h
//! maps them to pixels). Along a side, `begin` counts texels in the direction of the side's axis: i
//! on the bottom (j = 0) and top (j = h) sides, j on the left (i = 0) and right (i = w) sides.

#include <rectatlas/chart/chart.h>

#include <cstdint>
#include <string_view>
#include <vector>

namespace rectatlas::chart {

enum class Side : std::uint8_t { kBottom = 0, kRight = 1, kTop = 2, kLeft = 3 };

//! "bottom", "right", "top" or "left".
std::string_view side_name(Side side);

//! One segment seen from one chart: samples `begin` … `begin + texels` of `side` are the same
//! surface points as samples of the neighbour's side: with t = 0 … texels, this side's sample
//! begin + t is the neighbour's sample neighbour_begin + t, or neighbour_begin + texels − t when
//! `reversed`. End samples are shared with the adjacent run (and with corner or fixed vertices).
struct BorderRun {
  Side side = Side::kBottom;
  std::int64_t begin = 0;
  std::int64_t texels = 0;
  Index segment = kInvalidIndex;  //!< index into Borders::segments
  Index neighbour =
      kInvalidIndex;  //!< kInvalidIndex on the mesh boundary; the chart itself on a seam
  Side neighbour_side = Side::kBottom;
  std::int64_t neighbour_begin = 0;
  bool reversed = false;
};

//! Per chart, its runs side by side: bottom, right, top, left, each side by increasing `begin`,
//! tiling every side from 0 to its length exactly.
using BorderTable = std::vector<std::vector<BorderRun>>;

//! The border table of a chart set (every segment appears once from each of its sides).
//! \throws MethodError when a loop step straddles a corner or a segment lacks its other side,
//! which check_chart_set() would have reported.
BorderTable border_table(const ChartSet& charts);

//! The sample (i, j) at position `along` of `side` of a w × h chart.
std::array<std::int64_t, 2> side_sample(Side side, std::int64_t along, const ChartRectangle& r);

}  // namespace rectatlas::chart
