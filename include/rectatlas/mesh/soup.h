#pragma once
//! \file soup.h
//! \brief PolygonSoup: indexed polygons exactly as a file stores them, before any repair.
//!
//! Readers produce a soup; mesh::repair() turns it into a manifold, oriented half-edge Mesh.
//! Faces are stored in compressed rows: face f has the corners
//! face_start[f] .. face_start[f+1]-1 of the per-corner arrays.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace rectatlas {

//! Marks an absent per-corner texcoord or normal index.
inline constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

struct PolygonSoup {
  std::vector<Eigen::Vector3d> positions;  //!< one per vertex
  std::vector<Eigen::Vector2d> texcoords;  //!< OBJ `vt`; may be empty
  std::vector<Eigen::Vector3d> normals;    //!< OBJ `vn`; may be empty

  std::vector<std::uint32_t> face_start{0};  //!< #faces+1 offsets into the corner arrays
  std::vector<std::uint32_t> face_vertices;  //!< position index of each corner
  //! texcoord index of each corner, or kNoIndex; empty when no face has texcoords
  std::vector<std::uint32_t> face_texcoords;
  //! normal index of each corner, or kNoIndex; empty when no face has normals
  std::vector<std::uint32_t> face_normals;

  //! group index of each face (OBJ `g`); empty when the file has no groups
  std::vector<std::uint32_t> face_groups;
  std::vector<std::string> group_names;

  //! The reader's notes for people on what it read past, one line each ("3 lines with unknown
  //! keywords skipped, ..."); mesh::repair() carries them into RepairReport::warnings.
  std::vector<std::string> warnings;

  std::size_t num_faces() const { return face_start.size() - 1; }
  std::size_t face_size(std::size_t f) const { return face_start[f + 1] - face_start[f]; }

  //! Appends a face; the caller checks the indices (readers report bad ones with a line number).
  void add_face(const std::uint32_t* vertices, std::size_t count) {
    face_vertices.insert(face_vertices.end(), vertices, vertices + count);
    face_start.push_back(static_cast<std::uint32_t>(face_vertices.size()));
  }
};

}  // namespace rectatlas
