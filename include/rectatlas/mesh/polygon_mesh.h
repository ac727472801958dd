#pragma once
//! \file polygon_mesh.h
//! \brief A polygon mesh with shared vertices (the quad meshes of pde/quad_mesh.h and their
//! Catmull–Clark refinements): positions and faces in compressed rows.

#include <rectatlas/mesh/handle.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace rectatlas {

//! Faces counter-clockwise seen from outside; face f has the vertices
//! face_vertices[face_start[f]] … face_vertices[face_start[f + 1] − 1].
struct PolygonMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::uint32_t> face_start{0};  //!< per face, and one past the last
  std::vector<std::uint32_t> face_vertices;

  std::size_t num_vertices() const { return positions.size(); }
  std::size_t num_faces() const { return face_start.size() - 1; }
  std::size_t face_size(std::size_t f) const { return face_start[f + 1] - face_start[f]; }
  std::span<const std::uint32_t> face(std::size_t f) const {
    return {face_vertices.data() + face_start[f], face_size(f)};
  }
  void add_face(std::span<const std::uint32_t> vertices) {
    face_vertices.insert(face_vertices.end(), vertices.begin(), vertices.end());
    face_start.push_back(static_cast<std::uint32_t>(face_vertices.size()));
  }
};

//! A polygon mesh as triangles: what rectatlas::Mesh, the renderer and the validation of
//! `rectatlas info` read. Same genus, boundary and orientation.
struct TriangulatedPolygons {
  //! The polygon mesh's vertices, then one centre per face of more than 4 vertices.
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<Index> face_of_triangle;  //!< the polygon each triangle is part of
};

//! Triangles and quads are fanned from their corner with fewest faces (two quads that share
//! two sides, at a vertex of valence 2, get no common diagonal); a larger face is fanned from a
//! new vertex at the mean of its corners.
TriangulatedPolygons triangulate(const PolygonMesh& mesh);

}  // namespace rectatlas
