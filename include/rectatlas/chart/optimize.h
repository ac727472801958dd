#pragma once
//! \file chart_optimize.h
//! \brief Phase II, last step (Carr et al. 2006, §5.4): per-vertex minimization of the L2 texture
//! stretch of Sander et al. 2001 over every chart, keeping the rectangles and the texel-exact
//! borders.
//!
//! Each vertex of a chart's cut surface moves within its one-ring to lower Σ A₃ L2² of the faces
//! around it (over-relaxed Newton step on its 2 × 2 Hessian, backtracking until the energy drops
//! and no face around it gets a UV area below min_area; the L2 term itself grows without bound as
//! a face degenerates). Interior vertices move freely; a vertex inside a border segment slides
//! along its rectangle side, and its copy in the chart across the segment slides by the same
//! texel offset (in the opposite loop direction), so both sides keep the same offsets
//! (docs/architecture.md, invariant 3); fixed and corner vertices stay put.

#include <rectatlas/chart/corners.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>
#include <rectatlas/param/stretch.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace rectatlas::chart {

struct StretchOptimizationOptions {
  //! Sweeps over all vertices (interior vertices of every chart, then the border vertices).
  //! 0: no optimization.
  int sweeps = 40;
  //! Each vertex's Newton step is scaled by this before backtracking, in (0, 2). Vertex-by-vertex
  //! sweeps spread stretch across a chart slowly; over-relaxation (as in SOR) speeds that up:
  //! at 1.9, 25 sweeps lower the energy about as far as 60 plain Newton sweeps.
  double over_relaxation = 1.9;
  //! Stop early when a sweep lowers Σ A₃ L2² by less than this fraction.
  double min_relative_gain = 1e-4;
  //! Let border vertices slide along their sides (with their copies across the border).
  bool move_border = true;
  //! No move may leave a face with a UV area below this, in texels².
  double min_area = 1e-9;
  //! Worker threads (0: all cores). The result is the same for every value: charts are swept
  //! in parallel, each in a fixed order, and the border vertices in fixed groups of vertices
  //! that share no face.
  int threads = 0;
};

struct StretchOptimizationResult {
  int sweeps = 0;              //!< sweeps run
  std::size_t moves = 0;       //!< accepted vertex moves
  double energy_before = 0.0;  //!< Σ A₃ L2² (texel units) before
  double energy_after = 0.0;
  double seconds = 0.0;
};

//! Optimizes `corner_uv` (per face, texel coordinates of vertices(f)[k] in its chart's
//! rectangle, as embed_charts() gives) in place. \pre corner_uv has no flipped face and the
//! boundary of every chart is at its texel offsets (embed_charts()'s output).
//! \throws UsageError when sizes disagree or an option is out of range.
StretchOptimizationResult optimize_stretch(const Mesh& mesh, const cluster::Clustering& clustering,
                                           const Borders& borders,
                                           const std::vector<ChartRectangle>& rectangles,
                                           std::vector<std::array<Eigen::Vector2d, 3>>& corner_uv,
                                           const StretchOptimizationOptions& options = {});

}  // namespace rectatlas::chart
