#pragma once
// Uniform Catmull–Clark refinement by hand (catmull_clark_refine.cpp says why), the boundary a
// crease as OpenSubdiv's VTX_BOUNDARY_EDGE_ONLY.

#include <rectatlas/mesh/polygon_mesh.h>

namespace rectatlas::pde::detail {

//! `levels` ≥ 1 levels; the children of the vertices first (in their order), then of the faces,
//! then of the edges. Runs in the caller's task arena.
//! \throws UsageError for an edge of more than two faces or a result beyond 2³² corners.
PolygonMesh refine_uniform(const PolygonMesh& mesh, int levels);

}  // namespace rectatlas::pde::detail
