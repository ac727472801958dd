#pragma once
// The frame the pipeline computes in (rectatlas::make_atlas): the mesh moved to its bounding
// box's corner and scaled by its largest side into the unit cube, its positions snapped to a
// grid of 2^-32 there. A mesh and the same mesh scaled or moved then give the same numbers to every
// step, so the same atlas (rounding the scaled coordinates differently would otherwise break the
// exact ties of a refined mesh differently), and coordinates near 1e300 or 1e-300 neither
// overflow nor underflow.

#include <rectatlas/pipeline/make_atlas.h>

#include <Eigen/Core>

namespace rectatlas::detail {

struct CanonicalFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double scale = 1.0;  //!< a position is origin + scale × its canonical one
  //! The canonical positions are on the 2^-32 grid; false where snapping would have collapsed or
  //! turned a face (one thinner than 2^-32 of the box), and the mesh is only moved and scaled.
  bool snapped = false;
};

//! The frame of `mesh` and the mesh in it (same connectivity and indices).
CanonicalFrame canonical_frame(const Mesh& mesh);
Mesh to_canonical(const Mesh& mesh, CanonicalFrame& frame);

//! A clustering of the input, its lengths in the canonical frame.
cluster::Clustering clustering_to_canonical(cluster::Clustering c, const CanonicalFrame& frame);
//! Options whose absolute lengths (texels_per_unit) are in the canonical frame.
AtlasOptions options_to_canonical(AtlasOptions o, const CanonicalFrame& frame);

//! Puts a result made in the frame back into the input's: the vertices the input had get its
//! positions exactly, inserted ones theirs mapped back; lengths, areas and densities are scaled.
//! The metrics, free of units, stay as measured in the frame (measured again they would differ
//! by the snapping, 1e-10 or so, and overflow for coordinates near 1e300).
void from_canonical(AtlasResult& r, const Mesh& input, const CanonicalFrame& frame);

}  // namespace rectatlas::detail
