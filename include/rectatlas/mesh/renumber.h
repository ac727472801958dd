#pragma once
// A mesh with its faces (and optionally its vertices) renumbered, for memory locality: the
// stages walk a mesh by adjacency, and a file's order can scatter neighbouring faces over the
// whole mesh (dragon's: three quarters of its edges join faces more than 1000 apart).

#include <rectatlas/mesh/mesh.h>

#include <span>
#include <vector>

namespace rectatlas::mesh::detail {

struct Renumbered {
  Mesh mesh;                         // the same triangles, each keeping its corner order
  std::vector<Index> face_source;    // per new face, the old one
  std::vector<Index> vertex_source;  // per new vertex, the old one
  std::vector<Index> new_face;       // per old face, the new one
  std::vector<Index> new_vertex;     // per old vertex, the new one
};

// Faces in `order` (new → old, a permutation); vertices numbered by first use in that order
// (isolated ones last) when `renumber_vertices`, else as they were.
Renumbered renumber(const Mesh& mesh, std::span<const Index> order, bool renumber_vertices);

// The faces sorted along a Morton curve through their centroids (ties in index order): faces
// near in space come near in index.
std::vector<Index> spatial_order(const Mesh& mesh);

}  // namespace rectatlas::mesh::detail
