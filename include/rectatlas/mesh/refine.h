#pragma once
//! \file refine.h
//! \brief Longest-edge bisection of a coarse mesh, for meshes whose triangles are large against
//! the charts (docs/chart.md): the surface stays the same, the triangles get smaller.

#include <rectatlas/mesh/mesh.h>

#include <cstddef>

namespace rectatlas::mesh {

struct RefineOptions {
  //! Split every edge longer than this (surface units; positive and finite).
  double max_length = 0.0;
  //! Stop once another split would take the mesh past this many faces (each split adds one or
  //! two), so the cost of what follows stays a bounded multiple of the input's whatever
  //! max_length asks for; RefineResult::stopped says so.
  std::size_t max_faces = std::size_t{1} << 24;
  //! Where two triangles lie in one plane (their normals within 1e-6 rad) and one of them has an
  //! angle under 20°, flip their edge to the other diagonal when that makes them Delaunay,
  //! before and after every split: a flat polygon's fan of slivers turns into well-shaped
  //! triangles as the points are added, instead of into thinner slivers. The surface stays
  //! exactly the same.
  bool flip_flat = true;
};

struct RefineResult {
  std::size_t edges_split = 0;
  std::size_t edges_flipped = 0;
  //! max_faces was reached with edges longer than max_length left; longest_left is the longest.
  bool stopped = false;
  double longest_left = 0.0;
};

//! Splits every edge longer than options.max_length at its midpoint, the longest first, until
//! none is left or options.max_faces is reached. Vertex, half-edge and face attributes follow
//! Mesh::split_edge(). Deterministic, and the same for the mesh scaled by any factor: lengths are
//! ranked relative to max_length in steps of 2^-20 of it, and equal ranks by edge index.
//! \throws UsageError when max_length is not positive and finite or max_faces is below the
//! mesh's face count.
RefineResult bisect_long_edges(Mesh& mesh, const RefineOptions& options);

//! The same surface with every triangle split in four at its edges' midpoints (the "midpoint
//! subdivision"): the input's vertices keep their indices, edge e's midpoint is vertex
//! num_vertices() + e, and face f becomes faces 4f .. 4f+3 (its corner triangles at vertices 0,
//! 1, 2, then the middle one). Attributes are not carried. Used to ask whether a result depends
//! on the tessellation rather than the surface.
Mesh subdivide_midpoint(const Mesh& mesh);

//! The largest face count a coarse mesh of `faces` faces is refined to by the pipeline
//! (rectatlas::make_atlas, `--refine`): kRefineGrowth × faces, at least kRefineFloor.
std::size_t refine_face_budget(std::size_t faces);
inline constexpr std::size_t kRefineGrowth = 4;
inline constexpr std::size_t kRefineFloor = 8192;

}  // namespace rectatlas::mesh
