#pragma once
// Cluster re-alignment (§4.4): re-centring on the area-weighted centre of mass, re-orientation
// along the principal axes of the covariance of eq. (2), and the aspect a from its eigenvalues.

#include <rectatlas/cluster/cluster.h>

#include "cluster/growth.h"

namespace rectatlas::cluster::detail {

//! Faces of each cluster, in face order.
std::vector<std::vector<Face>> members(const std::vector<Index>& face_cluster, std::size_t count);

//! Moves and rotates the flattening of the cluster's faces into its new frame, updates the
//! frame (θ accumulates, aspect from the eigenvalue ratio) and picks the new centre face: the
//! face whose flattening contains the origin, else the one whose centroid is nearest to it.
void realign(const MeshCache& cache, const std::vector<Face>& faces, std::vector<Uv3>& uv,
             ClusterFrame& frame);

}  // namespace rectatlas::cluster::detail
