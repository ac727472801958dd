#pragma once
//! \file chart.h
//! \brief Phase II (Carr et al. 2006, §5): every cluster becomes a chart mapped onto an exact
//! w × h rectangle of texels, with texel-exact borders.
//!
//! parameterize() runs the steps of chart_borders.h (§5.1–5.2), chart_corners.h (§5.2),
//! chart_embed.h (§5.3) and chart_optimize.h (§5.4) on a copy of the mesh, raising γ until every
//! chart fits a rectangle. The output mesh is the input with vertices inserted on edges (corners,
//! crossing edges): the surface is unchanged, and source_face maps every face back.

#include <rectatlas/chart/borders.h>
#include <rectatlas/chart/corners.h>
#include <rectatlas/chart/embed.h>
#include <rectatlas/chart/optimize.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace rectatlas::chart {

struct ChartOptions {
  //! γ, texels per unit of 3D arc length. 0: chosen from `resolution`.
  double texels_per_unit = 0.0;
  //! When texels_per_unit is 0: γ is chosen so that the charts' sample blocks, (w+1)×(h+1)
  //! texels each, add up to about resolution² × packing_fill texels, i.e. an atlas of about
  //! resolution × resolution once packed at that fill.
  int resolution = 1024;
  double packing_fill = 0.8;
  //! Texel lengths per §5.2 follow 3D arc length, which gives charts with long, jagged or
  //! cap-like borders far more or fewer texels than their area: balanced, each chart's segments
  //! are scaled (by at most max_density_factor either way, the two sides of a segment agreeing)
  //! so that its rectangle gets about γ² × its area texels.
  bool balance_texel_density = true;
  double max_density_factor = 3.0;
  //! When a chart cannot be mapped to a rectangle at the current γ (a side would get no texel, a
  //! corner cannot be placed), γ is multiplied by this and everything is redone, at most
  //! max_gamma_attempts times in all.
  double gamma_growth = 1.5;
  int max_gamma_attempts = 12;
  //! A chart whose embedding leaves a face collapsed — UV area below collapse_ratio × its
  //! nominal γ² × surface area, or L∞ stretch above 1 / collapse_ratio (in units of 1/γ) —
  //! is split in two and Phase II is redone, at most
  //! max_split_rounds times (each round splits every such chart). Thin arms of badly shaped
  //! charts otherwise collapse onto a rectangle side.
  double collapse_ratio = 1e-3;
  //! A chart of at least split_min_faces faces whose embedding stretches it so much that its
  //! own SE (its area over its L2-stretch energy at its own density) is below split_below_se is
  //! split in two as well, at its most stretched face: one such chart can hold half of a mesh's
  //! excess stretch. 0 disables.
  double split_below_se = 0.05;
  std::size_t split_min_faces = 64;
  int max_split_rounds = 32;
  //! A split round reuses the solve of every chart whose disk (positions, triangles, boundary
  //! texel positions) is exactly as in the round before, instead of solving it again. The result
  //! is the same either way (a solve depends on its disk alone); false is for checking that.
  bool reuse_embeddings = true;
  //! Border fairing before §5: where a border between two charts zigzags along mesh edges, a
  //! border vertex whose chart wedge spans less than 180° − fair_min_turn_degrees (3D angles) is
  //! cut off along the chord between the midpoints of its two border edges and goes to the chart
  //! across, so that the border runs straighter and §5.3's straight rectangle sides stretch the
  //! faces along it less. Vertices are inserted on edges only; the surface stays the same.
  bool fair_borders = true;
  double fair_min_turn_degrees = 30.0;
  //! §5.2's corner placement and its search.
  CornerOptions corners;
  //! §5.3 and the Yoshizawa relaxation.
  RectangleEmbeddingOptions embedding;
  //! §5.4 per-vertex stretch optimization.
  StretchOptimizationOptions optimization;
  //! Worker threads (0: all cores). Results never depend on it.
  int threads = 0;
  //! Called with a short stage name as the work advances. May be empty.
  std::function<void(const std::string&)> progress;
};

//! How γ was chosen from ChartOptions::resolution.
struct GammaChoice {
  double gamma = 0.0;             //!< the first γ tried
  double requested_texels = 0.0;  //!< resolution² × packing_fill
  //! Estimated texels of the sample blocks when every segment gets its minimum of one texel.
  double minimum_texels = 0.0;
  //! The requested texels were below twice minimum_texels, and γ was chosen for that instead:
  //! the resolution is too low for these charts, and the atlas comes out larger.
  bool resolution_raised = false;
  //! γ was lowered so that no chart is longer than `resolution` texels: the atlas comes out
  //! smaller, and a chart narrower than a texel at that γ gets the one-texel minimum width.
  bool length_capped = false;
};

//! Every rectangle side is at least one texel, so every chart has at least 2 × 2 samples: a
//! chart narrower than half a texel at γ (its area × γ² over its longer side) is widened to
//! that minimum, and sampled more densely across than along.
inline constexpr double kWidenedBelowTexels = 0.5;

struct ChartStats {
  GammaChoice gamma_choice;  //!< with texels_per_unit, only its gamma is set
  //! The charts widened to the one-texel minimum (kWidenedBelowTexels), in chart order.
  std::vector<Index> charts_widened;
  int gamma_attempts = 0;             //!< 1 when the first γ worked
  std::size_t vertices_inserted = 0;  //!< border fairing, corners and crossing-edge splits
  std::size_t vertices_faired = 0;    //!< border vertices whose wedge the fairing cut off
  std::size_t crossing_edges_split = 0;
  int split_rounds = 0;                     //!< rounds that split collapsed charts
  std::size_t charts_split = 0;             //!< charts added by those splits
  std::size_t embeddings_reused = 0;        //!< chart solves taken from the round before
  param::StretchSummary stretch_embedded;   //!< after §5.3 and the relaxation
  param::StretchSummary stretch_optimized;  //!< after §5.4 (the final one)
  double seconds_borders = 0.0;             //!< borders, texel lengths, corners (all γ attempts)
  double seconds_embedding = 0.0;
  double seconds_optimization = 0.0;
  double seconds_total = 0.0;
};

struct ChartSet {
  //! The refined mesh: the input with vertices inserted on edges (same surface). Its vertices
  //! keep the input's indices (inserted ones follow); its faces are numbered chart by chart, for
  //! memory locality, and source_face maps them back.
  Mesh mesh;
  //! Per face of `mesh`, the input face it lies in.
  std::vector<Face> source_face;
  //! The clustering carried onto `mesh` (face → chart, seams). It has the input's charts first,
  //! then the ones split off (ChartStats::charts_split).
  cluster::Clustering clustering;
  Borders borders;
  //! Per chart: w, h and its corners.
  std::vector<ChartRectangle> rectangles;
  //! Per face of `mesh`, the texel coordinates of vertices(f)[k] in its chart's rectangle
  //! [0, w] × [0, h] (the texel convention of docs/architecture.md, before the atlas offset).
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uv;
  double gamma = 0.0;  //!< the γ used in the end
  ChartStats stats;
};

//! Phase II. \throws UsageError for invalid options; MethodError when no γ within
//! max_gamma_attempts works (the message names the chart and the reason) or a chart's
//! embedding fails.
ChartSet parameterize(const Mesh& mesh, const cluster::Clustering& clustering,
                      const ChartOptions& options = {});

//! Stretch summary of a chart set (docs/architecture.md, invariant 5) over its mesh and corner_uv.
param::StretchSummary chart_stretch(const ChartSet& charts);

//! Checks invariants 1–3 of docs/architecture.md on a chart set: faces in one chart each; per face
//! positive UV area inside its rectangle; boundary nodes on the rectangle's sides, corners at its
//! four corners; both sides of every border edge at matching texel offsets. Empty when all hold,
//! else the first violation.
std::string check_chart_set(const ChartSet& charts);

}  // namespace rectatlas::chart
