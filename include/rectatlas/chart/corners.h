#pragma once
//! \file chart_corners.h
//! \brief Phase II, second step (Carr et al. 2006, §5.2): each chart's rectangle size and its four
//! corner vertices at exact texel offsets along its boundary loop ℓ.
//!
//! Charts are visited in order. For chart k the lower-left corner is the boundary vertex nearest to
//! a corner of the bounding box of its Phase I flattening; with p its texel perimeter and α the
//! box's aspect (height / width), w = ⌊p / (2 + 2α)⌋ and h = p/2 − w; the other corners lie w,
//! w + h and 2w + h texels further counter-clockwise. A corner that falls inside a segment splits
//! it there, at the segment's vertex nearest to the target (by arc length), into two segments of
//! integer texel lengths: the split shows in the neighbour's loop too, as a fixed vertex the
//! neighbour visits later ("corners from previously visited patches").
//!
//! Beyond the paper, the choice is searched (CornerOptions): a rectangle whose boundary is close
//! to a similarity image of the chart's flattened boundary gives a shape-preserving embedding
//! close to that similarity, so low stretch.

#include <rectatlas/chart/borders.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rectatlas::chart {

struct ChartRectangle {
  std::int64_t width = 0;   //!< w, texels
  std::int64_t height = 0;  //!< h, texels
  //! Index into Borders::loops[chart] of the step that starts at each corner: lower-left,
  //! lower-right, upper-right, upper-left.
  std::array<std::size_t, 4> corner_step{};
  std::array<Vertex, 4> corners;
};

struct CornerResult {
  std::vector<ChartRectangle> charts;  //!< per chart, when ok
  bool ok = false;
  //! When not ok: the chart and why, e.g. "a side would get no texel (perimeter 2)"; the caller
  //! raises γ and tries again.
  Index failed_chart = kInvalidIndex;
  std::string reason;
};

//! How the lower-left corner and the width are chosen.
struct CornerOptions {
  //! The lower-left candidates tried: the boundary vertices nearest the corners of the Phase I
  //! box, nearest first; each with every width within width_search texels of
  //! ⌊p / (2 + 2α)⌋ that puts all four corners on vertices. The loop's vertices are placed on
  //! the rectangle at their texel offsets and compared, by weighted least squares (Procrustes),
  //! with the best similarity image of their Phase I coordinates; the placement leaving the
  //! smallest relative residual is taken (§5.2's own unless another is smaller by over 1e-9). 0
  //! keeps §5.2's rule alone: the nearest candidate whose corners all land on vertices, w within
  //! three texels of the formula.
  std::size_t lower_left_candidates = 2;
  std::int64_t width_search = 6;
  //! Then, up to refine_rounds times while it finds a better placement: the best placement's
  //! similarity maps the rectangle's four corners onto the flattening, and the loop vertices
  //! nearest them are tried as the lower-left corner, with widths within refine_width texels of
  //! the side leaving that corner (which turns the rectangle where the frame of the Phase I box
  //! does not fit it).
  int refine_rounds = 4;
  std::int64_t refine_width = 4;
};

//! Places the corners of every chart, splitting segments of `borders` (texel lengths assigned)
//! in place; afterwards each loop starts at its lower-left corner (corner_step[0] == 0). Where no
//! vertex lies within a texel of a corner's target, a vertex is inserted on the border edge there
//! (Mesh::split_edge: the surface is unchanged), and `mesh` and `clustering` grow together: new
//! faces keep their chart, corner coordinates are interpolated along the edge. `borders` is left
//! partly split when the result is not ok; rebuild it to retry.
CornerResult place_corners(Mesh& mesh, cluster::Clustering& clustering, Borders& borders,
                           const CornerOptions& options = {});

//! The texel offset, counter-clockwise from the lower-left corner, of each step's start in a
//! chart's loop; the loop's perimeter is offsets.back() + texels of the last step.
std::vector<std::int64_t> step_offsets(const Borders& borders, Index chart,
                                       const ChartRectangle& rectangle);

//! Checks the rectangles: corners at offsets 0, w, w + h, 2w + h of each loop, w, h ≥ 1,
//! 2(w + h) = the perimeter, every corner a fixed vertex. Empty when all hold.
std::string check_corners(const Borders& borders, const CornerResult& corners);

}  // namespace rectatlas::chart
