#pragma once
//! \file write.h
//! \brief Mesh writers (OBJ, PLY), each through a temporary file renamed over the target.

#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/polygon_mesh.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rectatlas::io {

//! What write_obj puts besides positions and faces.
struct ObjWriteOptions {
  //! Per-corner texture coordinate: corner_uv[h] is the UV of to_vertex(h) in face(h).
  //! Null: no `vt`. Equal UVs at a vertex are written once.
  const HalfedgeAttribute<Eigen::Vector2d>* corner_uv = nullptr;
  //! Face group: faces are written grouped by value, ascending, each group under
  //! `g group_names[value]` (or `g group_<value>` when names are missing). Null: no groups.
  const FaceAttribute<std::uint32_t>* face_group = nullptr;
  std::vector<std::string> group_names;
  std::string header_comment;  //!< written as `# ...` lines at the top; may be empty
};

//! Writes Wavefront OBJ with round-trip exact coordinates, through a temporary file renamed over
//! `path`. \throws Error when the file cannot be written.
void write_obj(const std::string& path, const Mesh& mesh, const ObjWriteOptions& options = {});

struct PlyWriteOptions {
  bool binary = true;  //!< binary little endian; false: ASCII
};

//! Writes PLY (double vertex coordinates, uint32 triangle lists) through a temporary file.
void write_ply(const std::string& path, const Mesh& mesh, const PlyWriteOptions& options = {});
//! A polygon mesh as PLY: its faces as they are (list counts uchar, or uint where a face has
//! more than 255 vertices).
void write_ply(const std::string& path, const PolygonMesh& mesh,
               const PlyWriteOptions& options = {});
//! A polygon mesh as OBJ (`v` lines with the shortest exact decimals, one `f` line per face),
//! `header` as a first comment line when not empty, and one `vn` per vertex (faces `f v//v`)
//! when `normals` has one per vertex.
//! \throws UsageError when normals is neither empty nor one per vertex.
void write_obj(const std::string& path, const PolygonMesh& mesh, const std::string& header = {},
               std::span<const Eigen::Vector3d> normals = {});

}  // namespace rectatlas::io
