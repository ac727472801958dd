#pragma once
//! \file pipeline.h
//! \brief The whole method in one call, as `rectatlas atlas` runs it: an optional bisection of
//! a coarse mesh's long edges, Phase I, Phase II, the packing, the invariant checks of
//! docs/architecture.md and the metrics.
//!
//! \code
//!   const rectatlas::AtlasResult r = rectatlas::make_atlas(mesh);
//!   // r.charts.mesh, r.charts.corner_uv (texels), r.atlas placements,
//!   r.metrics.stretch_efficiency
//! \endcode

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/refine.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace rectatlas {

//! AtlasOptions::refine: decide per mesh (see there).
inline constexpr double kAutoRefine = -1.0;

struct AtlasOptions {
  cluster::ClusterOptions cluster;
  chart::ChartOptions chart;
  atlas::PackOptions pack;
  //! Before Phase I, bisect every edge longer than refine × the chart radius
  //! (cluster::chart_radius()), longest first, with flips of flat slivers, up to
  //! mesh::refine_face_budget() faces (mesh::bisect_long_edges()); 0 keeps the mesh.
  //! kAutoRefine (the default): when the faces' mean longest edge is above kCoarseRatio × the
  //! chart radius, make the atlas with the mesh as it is, and unless its SE is kAutoRefineKeepSE
  //! or more, also with the mesh refined at kAutoRefineRatio, and keep the one of higher TE (a
  //! 12-triangle box keeps its six exact squares); on other meshes keep the mesh. Otherwise in
  //! [0, 100].
  double refine = kAutoRefine;
  //! Called with the name of each stage ("refining", "packing"; Phase II's own through
  //! chart.progress), for progress reports. May be empty.
  std::function<void(const std::string&)> progress;
};

//! A mesh is coarse for kAutoRefine when its mean longest edge is above this × the chart radius
//! (spot 0.27; the other shared meshes 0.06–0.19).
inline constexpr double kCoarseRatio = 0.2;
//! The bisection kAutoRefine tries on a coarse mesh.
inline constexpr double kAutoRefineRatio = 0.25;
//! A coarse mesh whose atlas as it is reaches this SE is not refined by kAutoRefine.
inline constexpr double kAutoRefineKeepSE = 0.85;

//! What the refinement did.
struct RefineReport {
  double mean_longest_edge = 0.0;  //!< of the input mesh
  double chart_radius = 0.0;       //!< cluster::chart_radius() of the input mesh
  //! kAutoRefine found the mesh coarse.
  bool coarse = false;
  //! kAutoRefine found the mesh coarse, the atlas as it is below kAutoRefineKeepSE (or failed),
  //! and made both atlases.
  bool compared = false;
  //! The TE of each atlas kAutoRefine made, none where it was not made or its making failed.
  std::optional<double> te_unrefined, te_refined;
  //! The atlas is on the bisected mesh; then the rest says how (split.stopped: at
  //! mesh::refine_face_budget() faces, with edges up to split.longest_left left).
  bool refined = false;
  double max_edge = 0.0;
  mesh::RefineResult split;
  std::size_t faces_before = 0;
};

struct AtlasResult {
  //! The mesh Phase I ran on: the input, or the input with its long edges bisected. The
  //! charts' own mesh (charts.mesh) has Phase II's inserted vertices too.
  Mesh mesh;
  chart::ChartSet charts;
  atlas::Atlas atlas;
  atlas::Metrics metrics;
  RefineReport refine;
  double seconds_cluster = 0.0;  //!< Phase I, of the atlas kept
};

//! Phase I (or `clustering` when given, made with options.cluster on this very mesh; no
//! refinement then), Phase II and the packing, each checked against the invariants of
//! docs/architecture.md.
//! Deterministic: the same mesh and options give the same result on any thread count. It all
//! runs on the mesh moved and scaled into the unit cube, positions snapped to 2^-32 of it, so
//! the same mesh scaled or moved gives the same charts, and coordinates near 1e300 or 1e-300
//! work; the result is put back into the input's frame (the input's vertices keep their exact
//! positions), its metrics as measured in the unit cube.
//! \throws UsageError for invalid options; MethodError when a stage fails or an invariant does
//! not hold (with kAutoRefine on a coarse mesh, only when both attempts fail).
AtlasResult make_atlas(const Mesh& mesh, const AtlasOptions& options = {},
                       const cluster::Clustering* clustering = nullptr);

}  // namespace rectatlas
