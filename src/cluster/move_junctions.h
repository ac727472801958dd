#pragma once
// Junction moves after the border straightening: where three clusters meet, the meeting point
// moves to where the three clusters are closer to rectangles, and the three borders from it
// are redrawn as shortest paths.

#include <rectatlas/cluster/cluster.h>

#include "cluster/cluster_state.h"

namespace rectatlas::cluster::detail {

struct JunctionResult {
  std::size_t junctions = 0;  //!< junctions moved
  std::size_t faces = 0;      //!< faces that changed cluster
};

//! One pass over the vertices where exactly three clusters meet, inside the mesh and away from
//! creases, none of them seamed (in vertex order; a vertex a move has taken away is skipped).
//! For each, candidate places are tried: the point on the chord between the far ends of a
//! cluster's two borders there (which makes that side straight) and points around it in eight
//! directions at two distances. The three borders are redrawn from the candidate to their far
//! ends as shortest paths through the three clusters (BorderEditor), which must stay disks; the
//! move kept is the one that raises the sum of the three clusters' rectangularity (area of the
//! flattening / its bounding rectangle in the cluster's frame) the most, if any does. Moved
//! faces get flattenings continued from their new cluster's, with a distortion of at most
//! max_distortion, and are no longer by_criteria. Junctions with disjoint clusters are worked
//! on side by side; the result does not depend on the thread count.
JunctionResult move_junctions(ClusterState state, double max_distortion);

}  // namespace rectatlas::cluster::detail
