#pragma once
//! \file catmull_clark.h
//! \brief Catmull–Clark subdivision of a polygon mesh (the quad mesh of an atlas, §7 Fig. 9):
//! uniform refinement by L levels, and optionally the limit surface's positions and normals at
//! the refined vertices. The refinement alone is written out (OpenSubdiv's general topology
//! refinement was the bottleneck: BENCHMARKS.md), giving OpenSubdiv's vertices to round-off and
//! its quads (tested); the limit is OpenSubdiv's.
//!
//! The mesh boundary is kept as a sharp crease (OpenSubdiv's VTX_BOUNDARY_EDGE_ONLY: boundary
//! edges follow the cubic B-spline of the boundary polygon, corners of one face stay put).

#include <rectatlas/mesh/polygon_mesh.h>

#include <Eigen/Core>

#include <vector>

namespace rectatlas::pde {

struct CatmullClarkOptions {
  int levels = 1;  //!< uniform refinement levels, 1 … 6 (each multiplies the faces by 4)
  //! Move the refined vertices onto the limit surface and compute its normals there.
  bool limit = false;
};

struct CatmullClarkResult {
  PolygonMesh mesh;  //!< all quads, their vertices on the last level (or the limit)
  //! Unit limit normals per vertex (empty unless options.limit; zero where the limit tangents
  //! are parallel).
  std::vector<Eigen::Vector3d> normals;
  //! The refined positions before the limit step (empty unless options.limit): the limit lies
  //! within a fraction of an edge of them.
  std::vector<Eigen::Vector3d> refined_positions;
  double seconds = 0.0;
};

//! Runs in the caller's task arena (the refinement in parallel; the result does not depend on
//! the thread count).
//! \throws UsageError for levels outside 1 … 6, an empty mesh, a face of fewer than 3 vertices,
//! a vertex index out of range or an edge of more than two faces; MethodError when OpenSubdiv
//! rejects the topology for the limit.
CatmullClarkResult catmull_clark(const PolygonMesh& mesh, const CatmullClarkOptions& options = {});

}  // namespace rectatlas::pde
