#pragma once
//! \file chart_embed.h
//! \brief Phase II, third step (Carr et al. 2006, §5.3): every chart embedded in its w × h
//! rectangle of texels.
//!
//! Boundary vertices go to their texel offsets along ℓ from the lower-left corner (whole texels at
//! fixed vertices and corners, arc-length fractions in between — the same offsets from both sides
//! of a shared segment); crossing edges (interior edges whose two ends land on one side of the
//! rectangle, which would flatten their triangles) are split at their midpoints first; interior
//! vertices come from the convex-combination embedding of embedding.h, then the stretch
//! relaxation of Yoshizawa et al. 2004 re-solves it with stretch-scaled weights.

#include <rectatlas/chart/corners.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/param/embedding.h>

#include <array>
#include <vector>

namespace rectatlas::chart {

//! Options of embed_charts().
struct RectangleEmbeddingOptions {
  //! The convex-combination embedding of each chart (weights, tolerances).
  param::EmbeddingOptions embedding;
  //! Stretch relaxation of Yoshizawa, Belyaev, Seidel 2004 (§5.4): after the first solve, up to
  //! this many re-solves with each neighbour's weight divided by its local L2 stretch raised to
  //! `relaxation_power` (the divisors accumulate); a chart keeps its best solve by L2 stretch.
  //! 0: the plain convex embedding.
  int relaxation_iterations = 4;
  double relaxation_power = 1.0;
  //! Worker threads for the per-chart solves; 0: all cores. The result does not depend on it.
  int threads = 0;
};

struct RectangleEmbedding {
  //! Per face: the texel coordinates of vertices(f)[k] in its chart's rectangle [0, w] × [0, h].
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uv;
  std::size_t crossing_edges_split = 0;  //!< vertices inserted at crossing-edge midpoints
  std::size_t flipped = 0;               //!< faces with non-positive texel area (0 expected)
  //! Faces thinner than 1/1000 of a texel in area: slivers the stretch optimization must remove
  //! (they ruin SE); counted, not repaired, for now.
  std::size_t slivers = 0;
  //! Relaxation solves that improved a chart (summed over charts).
  std::size_t relaxation_steps_kept = 0;
  double seconds = 0.0;
};

//! The position on a w × h rectangle of the point `offset` texels counter-clockwise from its
//! lower-left corner (sides: bottom, right, top, left).
Eigen::Vector2d rectangle_point(double offset, std::int64_t w, std::int64_t h);

//! Embeds every chart (placed by place_corners) in its rectangle. May split crossing edges:
//! `mesh` and `clustering` grow together (surface unchanged), `borders` stays valid.
//! \throws MethodError when a chart's embedding fails (the message names the chart).
RectangleEmbedding embed_charts(Mesh& mesh, cluster::Clustering& clustering, const Borders& borders,
                                const CornerResult& corners,
                                const RectangleEmbeddingOptions& options = {});

}  // namespace rectatlas::chart
