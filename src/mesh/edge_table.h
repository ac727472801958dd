#pragma once
// Groups the directed edges of a triangle list by undirected edge in O(#triangles), without
// hashing: the building block of Mesh::from_triangles() and mesh::repair().

#include <rectatlas/mesh/handle.h>

#include <array>
#include <span>
#include <vector>

namespace rectatlas::detail {

//! Corner-edge c = 3t + k of triangle t runs from triangles[t][k] to triangles[t][(k+1) % 3].
struct EdgeTable {
  //! Corner-edges grouped by undirected edge; edge i owns incidences[start[i] .. start[i+1]).
  std::vector<Index> incidences;
  std::vector<Index> start{0};

  std::size_t num_edges() const { return start.size() - 1; }
  std::span<const Index> edge(std::size_t i) const {
    return {incidences.data() + start[i], incidences.data() + start[i + 1]};
  }
};

//! Builds the table; `removed[t]`, when given, excludes triangle t. Incidences within an edge are
//! in increasing corner-edge order; edges are ordered by (lower vertex, higher vertex).
EdgeTable build_edge_table(std::span<const std::array<Index, 3>> triangles,
                           std::size_t num_vertices, std::span<const char> removed = {});

inline Index edge_from(std::span<const std::array<Index, 3>> triangles, Index corner) {
  return triangles[corner / 3][corner % 3];
}
inline Index edge_to(std::span<const std::array<Index, 3>> triangles, Index corner) {
  return triangles[corner / 3][(corner % 3 + 1) % 3];
}

}  // namespace rectatlas::detail
