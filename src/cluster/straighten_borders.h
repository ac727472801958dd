#pragma once
// Border straightening after the final growth: the border between two clusters is replaced by
// the shortest edge path between its two ends, through the two clusters.

#include <rectatlas/cluster/cluster.h>

#include "cluster/cluster_state.h"

namespace rectatlas::cluster::detail {

struct StraightenResult {
  std::size_t borders = 0;  //!< borders replaced
  std::size_t faces = 0;    //!< faces that changed cluster
};

//! For every pair of clusters that meet along one chain of edges between two junctions (vertices
//! where a third cluster, a crease or the mesh boundary meets them), replaces the chain by the
//! shortest edge path between its ends through the inside of the two clusters, and gives each
//! face the cluster on its side of the new path. A pair is left as it is when either cluster has
//! a seam, when the chain runs along a crease, or when the result would not be two disks
//! without pinches, would put a crease inside a cluster, or would give a re-flattened face a
//! distortion above max_distortion (or a flip). Moved faces, and the faces of their new cluster
//! around them, get a conformal flattening continued from the rest of that cluster's; they are
//! no longer marked by_criteria. Chains are taken in the order of their first edge; borders of
//! disjoint cluster pairs are worked on side by side (oneTBB) with the same result, so it is
//! deterministic on any number of threads.
StraightenResult straighten_borders(ClusterState state, double max_distortion);

}  // namespace rectatlas::cluster::detail
