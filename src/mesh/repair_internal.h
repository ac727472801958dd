#pragma once
// The steps of mesh::repair(), split so that each file holds one concern.

#include <rectatlas/mesh/repair.h>

#include <array>
#include <string>
#include <vector>

namespace rectatlas::detail {

//! Triangles during repair: vertex indices into the soup, the soup corner of each triangle
//! corner (to carry texture coordinates), and the soup face each came from.
struct RepairTriangles {
  std::vector<std::array<Index, 3>> vertices;
  std::vector<std::array<Index, 3>> corners;
  std::vector<Index> source_face;
  std::vector<char> removed;
};

//! What make_manifold() produces: the triangles to build the mesh from (removed ones dropped,
//! orientation fixed, non-manifold vertices split into copies) and the new vertices' sources.
struct ManifoldResult {
  std::vector<std::array<Index, 3>> triangles;
  std::vector<std::array<Index, 3>> corners;
  std::vector<Index> source_face;
  std::vector<Index> source_vertex;  //!< per output vertex, its soup vertex
};

//! Detects duplicates (marking them removed), non-manifold edges and vertices and inconsistent
//! orientation, fixes orientation per component, splits non-manifold vertices and compacts the
//! vertex indices, dropping unreferenced vertices. Fills the matching report fields.
ManifoldResult make_manifold(RepairTriangles& tris, std::size_t num_vertices,
                             const mesh::RepairOptions& options, mesh::RepairReport& report);

}  // namespace rectatlas::detail
