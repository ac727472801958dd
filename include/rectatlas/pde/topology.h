#pragma once
//! \file topology.h
//! \brief The texel topology of an atlas (Carr et al. 2006, §7): which chart samples are the same
//! surface point, the change of frame across every side run, and the stars of charts around
//! every chart corner. Built once from the rectangles and the border table; no mesh needed.
//!
//! Chart k's samples are (i, j), 0 ≤ i ≤ w, 0 ≤ j ≤ h, in its own texel frame
//! (docs/architecture.md, "Texel convention"). Its *local* samples are numbered
//! first_local[k] + j·(w+1) + i. A border sample is stored by two charts (both sides of a seam
//! when a chart borders itself), a corner or fixed vertex by three or more: each such group is
//! one *surface sample* with one id and one owner, its copy of lowest local number.

#include <rectatlas/chart/border_table.h>
#include <rectatlas/chart/corners.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace rectatlas::pde {

//! An integer point of a chart's texel frame (it may lie outside the rectangle: a halo sample).
using Texel = std::array<std::int64_t, 2>;

//! A lattice isometry between two charts' texel frames: p' = R^turns p + offset, R the quarter
//! turn counter-clockwise. A tangent vector's texel-frame components change by R^turns alone.
struct FrameChange {
  int turns = 0;  //!< 0 … 3
  Texel offset{0, 0};

  Texel apply(const Texel& p) const;
  //! The change back.
  FrameChange inverse() const;
  //! This change after `first`.
  FrameChange after(const FrameChange& first) const;
};

//! One run of border_table() with the frame change onto its neighbour's texel frame (identity
//! and no neighbour on the mesh boundary).
struct SideRun {
  chart::BorderRun run;
  FrameChange to_neighbour;
};

//! One chart's part of a corner star: the chart and where the star's point is on its boundary.
struct StarEntry {
  Index chart = kInvalidIndex;
  Texel at{0, 0};
  //! Quadrants of the chart around the point: 1 at a rectangle corner, 2 on a side.
  int quadrants = 0;
};

//! The charts around a point where a chart corner lies (or where side copies alone add up to a
//! valence other than 4, e.g. three charts' sides meeting at a fixed vertex), in the cyclic order
//! of the surface (counter-clockwise: each entry's chart follows the previous one across a side
//! run).
struct CornerStar {
  std::size_t sample = 0;  //!< surface sample id
  std::vector<StarEntry> charts;
  //! Quadrants around the point: 4 where the grid is regular there.
  int valence = 0;
  //! The point is on the mesh boundary (the walk ended on runs without a neighbour).
  bool boundary = false;
  //! valence ≠ 4, or on the mesh boundary: no regular 3 × 3 grid neighbourhood exists there.
  bool extraordinary = false;
};

struct TexelTopology {
  std::vector<chart::ChartRectangle> rectangles;  //!< w × h per chart (corners unused)
  std::vector<std::size_t> first_local;           //!< per chart, and one past the last chart
  std::vector<std::size_t> sample_of_local;       //!< local sample → surface sample id
  std::vector<std::size_t> owner;          //!< surface sample id → its owner's local number
  std::vector<std::uint8_t> copies;        //!< surface sample id → its copies (1 … 255+)
  std::vector<std::uint8_t> on_boundary;   //!< surface sample id → on the mesh boundary
  std::vector<std::vector<SideRun>> runs;  //!< per chart, as border_table() lists them
  std::vector<CornerStar> stars;           //!< per sample with a corner or valence ≠ 4, by id
  std::size_t extraordinary = 0;           //!< stars that are extraordinary
  std::size_t boundary_extraordinary = 0;  //!< of those, on the mesh boundary

  std::size_t num_charts() const { return rectangles.size(); }
  std::size_t num_samples() const { return owner.size(); }
  std::size_t num_local() const { return first_local.back(); }
  std::size_t local(Index k, std::int64_t i, std::int64_t j) const {
    return first_local[k] +
           static_cast<std::size_t>(j) * static_cast<std::size_t>(rectangles[k].width + 1) +
           static_cast<std::size_t>(i);
  }
  //! The chart and texel of a local sample.
  std::pair<Index, Texel> chart_texel(std::size_t local) const;
};

//! The topology of charts with these rectangles and this border table.
//! \throws UsageError when the table does not have one list per rectangle, a run leaves its side
//! or names a chart that does not exist; MethodError when a run's two sides would join with a
//! reflection (a chart of negative orientation).
TexelTopology texel_topology(std::span<const chart::ChartRectangle> rectangles,
                             const chart::BorderTable& table);

//! Checks the topology against itself: every run's two ends meet as its frame change says, the
//! samples its texels join have one id, every owner is a copy of its sample. Empty when it holds.
std::string check_topology(const TexelTopology& topology);

}  // namespace rectatlas::pde
