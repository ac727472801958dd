#pragma once
// Splitting a chart in two, the fallback of parameterize() for a chart whose rectangle embedding
// collapses somewhere: a thin arm of a badly shaped chart can have its whole outline on one side
// of the rectangle, where the convex-combination map squeezes it below floating-point
// resolution. Cut off, the arm gets a rectangle of its own.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

namespace rectatlas::chart::detail {

// Splits chart k of `clustering` into the faces nearer (by face steps across glued edges) to
// `seed` than to the face farthest from it, which become a new chart appended at the end, and
// the rest. Edges between the two become chart borders. Keeps the split only when both parts
// are disks once cut along their seams (check_clustering() holds); returns whether it did.
bool split_chart(const Mesh& mesh, cluster::Clustering& clustering, Index k, Face seed);

}  // namespace rectatlas::chart::detail
