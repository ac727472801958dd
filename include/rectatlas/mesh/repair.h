#pragma once
//! \file repair.h
//! \brief Validation and repair: any PolygonSoup to a manifold, oriented, clean triangle Mesh.
//!
//! Fatal defects (NaN/Inf coordinates, indices out of range, faces with fewer than 3 corners)
//! throw InputError naming the element. Everything else is repaired and counted:
//! polygons are triangulated (as a fan, and counted, when self-intersecting or degenerate);
//! repeated-index, zero-area and duplicate triangles are removed; duplicate vertices are welded
//! on request; unreferenced vertices are dropped; non-manifold edges and vertices are split
//! apart; inconsistent orientation is fixed per connected component (`strict` rejects all of
//! these changes to the surface instead). A non-orientable component throws InputError.
//! Several components and open boundaries are valid. Areas are measured relative to the
//! bounding box in a frame scaled by a power of two, so coordinates near 1e300 or 1e-300 are
//! judged as at unit size.

#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/soup.h>

#include <cstddef>
#include <string>
#include <vector>

namespace rectatlas::mesh {

struct RepairOptions {
  //! Merge vertices whose positions are within weld_tolerance (default off).
  bool weld_vertices = false;
  //! Weld distance relative to the bounding-box diagonal; 0 merges only identical positions.
  double weld_tolerance = 0.0;
  //! Throw InputError, naming the first face or vertex concerned, instead of changing the
  //! surface: a face that would be removed (a repeated vertex, zero area, a duplicate of an
  //! earlier face, counted after any welding asked for), a polygon that only a fan covers
  //! (self-intersecting or degenerate), a non-manifold edge or vertex that would be split, a face
  //! that would be re-oriented. Still allowed: triangulating polygons, the welding asked for,
  //! dropping unreferenced vertices (they are not part of the surface).
  bool strict = false;
  //! Triangles with area <= degenerate_area * diagonal² are removed (relative, so scale-free).
  double degenerate_area = 1e-14;
  //! Names the input in messages (a path); empty for in-memory data.
  std::string source;
};

//! What validation found; counts refer to the input soup.
struct ValidationReport {
  std::size_t vertices = 0;              //!< `v` entries
  std::size_t referenced_vertices = 0;   //!< vertices some face uses
  std::size_t faces = 0;                 //!< polygons as read
  std::size_t polygons = 0;              //!< faces with more than 3 corners
  std::size_t repeated_index_faces = 0;  //!< triangles (after triangulation) repeating a vertex
  std::size_t zero_area_faces = 0;       //!< triangles with area below the threshold
  std::size_t duplicate_faces = 0;       //!< triangles with the same vertex set as an earlier one
  std::size_t nonmanifold_edges = 0;     //!< edges with more than two triangles
  std::size_t nonmanifold_vertices = 0;  //!< vertices with more than one fan (bow-ties)
  std::size_t inconsistent_edges = 0;    //!< manifold edges whose two triangles disagree
  bool is_clean() const {
    return referenced_vertices == vertices && polygons == 0 && repeated_index_faces == 0 &&
           zero_area_faces == 0 && duplicate_faces == 0 && nonmanifold_edges == 0 &&
           nonmanifold_vertices == 0 && inconsistent_edges == 0;
  }
};

//! What repair() changed.
struct RepairReport {
  ValidationReport input;                   //!< the defects found
  std::size_t triangles_from_polygons = 0;  //!< triangles created by triangulating polygons
  //! polygons without an ear-clipping triangulation (self-intersecting or degenerate): fans
  std::size_t polygons_triangulated_as_fans = 0;
  std::size_t faces_removed = 0;    //!< repeated-index + zero-area + duplicate
  std::size_t vertices_welded = 0;  //!< vertices merged into another
  std::size_t unreferenced_vertices_removed = 0;
  std::size_t vertices_added_by_split = 0;  //!< copies made to separate non-manifold parts
  std::size_t faces_flipped = 0;            //!< triangles re-oriented
  std::size_t components_reoriented = 0;    //!< components in which some triangle flipped
  //! The reader's notes (PolygonSoup::warnings), then one line per kind of change, for people
  //! ("3 zero-area faces removed").
  std::vector<std::string> warnings;
  //! The reader's notes alone: the first read_warnings.size() lines of `warnings`.
  std::vector<std::string> read_warnings;
};

struct RepairResult {
  Mesh mesh;
  RepairReport report;
  //! Per output vertex: its index in soup.positions (copies made by splitting share a source).
  std::vector<Index> source_vertex;
  //! Per output triangle: the soup face it came from.
  std::vector<Index> source_face;
  //! Per-corner texture coordinates when the soup had them (corner (0,0) where a face had none);
  //! empty otherwise.
  HalfedgeAttribute<Eigen::Vector2d> corner_texcoords;
  //! Face groups when the soup had them; empty otherwise. Names in group_names.
  FaceAttribute<std::uint32_t> face_groups;
  std::vector<std::string> group_names;
};

//! Finds the defects of a soup without changing it.
//! \throws InputError for fatal defects (see the file comment).
ValidationReport validate(const PolygonSoup& soup, const RepairOptions& options = {});

//! Repairs a soup into a Mesh. Deterministic: the output order follows the input order.
//! \throws InputError for fatal defects, non-orientable components, and any change to the
//! surface when options.strict is set (see RepairOptions::strict).
RepairResult repair(const PolygonSoup& soup, const RepairOptions& options = {});

}  // namespace rectatlas::mesh
