#pragma once
// Seeds on a lattice along a cross field: clusters grown from them as chessboard squares (eq. 1)
// in frames along the field tile the surface like a grid, with four clusters at most junctions.

#include "cluster/cross_field.h"
#include "cluster/growth.h"

namespace rectatlas::cluster::detail {

//! From the first unassigned face of each component (in face order), sites `spacing` apart along
//! the field's four directions (straight walks on the surface), breadth first; a site is kept
//! where no kept site lies nearer than 0.6 × spacing. Returns the kept sites' faces, in order.
std::vector<Face> lattice_seeds(const MeshCache& cache, const CrossField& field,
                                const std::vector<Index>& face_cluster, double spacing);

}  // namespace rectatlas::cluster::detail
