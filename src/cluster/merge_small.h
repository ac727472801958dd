#pragma once
// Small clusters merged into a neighbour after the border edits: a chart of a few faces gets a
// rectangle of a few texels, which stretches it badly (dragon's charts of under 100 faces hold
// 2.5% of its area and 11% of its excess stretch).

#include <rectatlas/cluster/cluster.h>

#include "cluster/cluster_state.h"

namespace rectatlas::cluster::detail {

//! Every cluster whose area is below min_area (in id order) joins the neighbour it shares the
//! longest border with among those that can take it: the union a disk that touches itself
//! nowhere, no crease inside, no seam in either, its re-flattened faces within max_distortion.
//! Merged clusters are left empty (the caller renumbers); returns how many.
std::size_t merge_small_clusters(ClusterState state, double max_distortion, double min_area);

}  // namespace rectatlas::cluster::detail
