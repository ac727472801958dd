#pragma once
//! \file chart_borders.h
//! \brief Phase II, first step (Carr et al. 2006, §5.1–5.2): chart boundaries, fixed vertices,
//! border segments and their texel lengths.
//!
//! Each chart is a disk once cut along its seams (cluster.h); its boundary is one loop of
//! half-edges, counter-clockwise around the chart. Walking a loop, the *other side* of each
//! half-edge is another chart, the same chart (a seam: the chart borders itself) or nothing (the
//! mesh boundary). A vertex is *fixed* where the other side changes along some loop (three or more
//! charts meet, a border starts or ends, a border meets the mesh boundary, T-junctions included);
//! a loop with no such vertex gets one at its lowest vertex index. Fixed vertices cut every loop
//! into *segments*; the two sides of a shared segment are the same edges, walked in opposite
//! directions, so a length given to a segment holds on both sides by construction.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rectatlas::chart {

//! A piece of chart border between two consecutive fixed vertices.
struct Segment {
  //! Half-edges of the first side's chart, in its loop order (counter-clockwise around it).
  std::vector<Halfedge> halfedges;
  Index chart = kInvalidIndex;  //!< the chart whose loop walks `halfedges`
  //! The chart on the other side (walking the opposite half-edges in reverse), `chart` itself for
  //! a seam, kInvalidIndex on the mesh boundary.
  Index other_chart = kInvalidIndex;
  Vertex start;             //!< fixed vertex where `halfedges` begins
  Vertex end;               //!< fixed vertex where it ends
  double length = 0.0;      //!< 3D arc length
  std::int64_t texels = 0;  //!< texel length (§5.2), 0 until assigned
};

//! One step of a chart's loop: a segment, walked forwards (as stored) or backwards.
struct LoopStep {
  Index segment = kInvalidIndex;
  bool reversed = false;
};

struct Borders {
  std::vector<Segment> segments;
  //! Per chart, its boundary loop ℓ as segments, counter-clockwise, starting at the step whose
  //! start vertex has the lowest index (ties: the first such step met).
  std::vector<std::vector<LoopStep>> loops;
  std::vector<std::uint8_t> fixed;  //!< per vertex: 1 for a fixed vertex
};

//! Finds the borders of a clustering (§5.1). \throws MethodError when a chart's cut surface is
//! not one loop (check_clustering() would have said so).
Borders find_borders(const Mesh& mesh, const cluster::Clustering& clustering);

//! §5.2: texels = 3D arc length × gamma rounded to the nearest even integer, at least 2, for every
//! segment (shared segments are stored once, so both sides agree); a segment that is a chart's
//! whole loop gets at least 4, so that every perimeter fits a 1 × 1 rectangle. \throws UsageError
//! for gamma <= 0 or not finite.
void assign_texel_lengths(Borders& borders, double gamma);

//! Texel lengths that give every chart about its share of texels by area instead: segment s gets
//! γ × its arc length × sqrt(f_a f_b), the geometric mean of per-chart factors of the charts on
//! its two sides (f_a alone on the mesh boundary), which a fixed point adjusts so that each
//! chart's texel perimeter approaches target_perimeter[k]; factors stay within
//! [1/max_factor, max_factor]. Rounding and the minimums are those of assign_texel_lengths().
//! Both sides of a segment still agree, by construction. A balance can go on from an earlier
//! one: `start` (per chart, or empty for all 1) is where the fixed point's factors start and
//! receives where they end, and the charts with settled[k] = 1 keep the factor they came with.
//! \throws UsageError for bad arguments.
void assign_balanced_texel_lengths(Borders& borders, double gamma,
                                   const std::vector<double>& target_perimeter,
                                   double max_factor = 3.0, std::vector<double>* start = nullptr,
                                   const std::vector<std::uint8_t>* settled = nullptr);

//! Perimeter of each chart's loop in texels (always even once lengths are assigned).
std::vector<std::int64_t> loop_perimeters(const Borders& borders);

//! Checks the border invariants: every boundary half-edge of every chart in exactly one segment
//! side, segments chained start-to-end around each loop, shared segments walked in opposite
//! directions by their two sides. Empty when they hold, else the first violation.
std::string check_borders(const Mesh& mesh, const cluster::Clustering& clustering,
                          const Borders& borders);

}  // namespace rectatlas::chart
