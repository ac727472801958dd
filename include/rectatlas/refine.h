#pragma once
//! \file refine.h
//! \brief Longest-edge bisection of a coarse mesh, for meshes whose triangles are large against
//! the charts (docs/chart.md): the surface stays the same, the triangles get smaller.

#include <rectatlas/mesh.h>

#include <cstddef>

namespace rectatlas::mesh {

struct RefineResult {
  std::size_t edges_split = 0;
};

//! Splits every edge longer than max_length at its midpoint, the longest first (ties: the lower
//! edge index), until none is left, and returns how many it split. Vertex, half-edge and face
//! attributes follow Mesh::split_edge(). Deterministic. \throws UsageError when max_length is not
//! positive and finite, or when the mesh would grow beyond max_faces faces.
RefineResult bisect_long_edges(Mesh& mesh, double max_length, std::size_t max_faces = 1u << 24);

}  // namespace rectatlas::mesh
