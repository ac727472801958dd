#pragma once
// Border smoothing after the final growth: faces that stick out of their cluster into a
// neighbour move to that neighbour.

#include <rectatlas/cluster/cluster.h>

#include "cluster/cluster_state.h"

namespace rectatlas::cluster::detail {

//! Moves every face that meets one other cluster along two edges and its own along the third
//! into that other cluster: the border takes the face's third edge instead of the other two, so
//! it gets shorter and a spike of faces is cut back from its tip. A face moves only
//! when both clusters stay disks (it leaves and joins along one edge whose opposite vertex is
//! its alone, or along two around a vertex inner to the cluster), never across a crease or next
//! to a seam, and at most once; its flattening is continued from its new cluster's (§4.2 cases
//! 1 and 2). Faces are visited in index order, so it is deterministic. Returns the moves.
std::size_t smooth_borders(ClusterState state);

}  // namespace rectatlas::cluster::detail
