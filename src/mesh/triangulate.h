#pragma once
// Triangulation of one polygon face for mesh::repair().

#include <rectatlas/mesh/handle.h>

#include <Eigen/Core>

#include <array>
#include <span>
#include <vector>

namespace rectatlas::detail {

//! Appends triangles over the local corner indices 0 .. n-1 of a simple polygon, keeping its
//! orientation: ear clipping in the plane of the Newell normal, which handles non-convex faces.
//! Falls back to a fan when no ear is found (self-intersecting or degenerate polygons) and then
//! returns false, so that the caller can say so: a fan of such a polygon overlaps itself.
bool triangulate_polygon(std::span<const Eigen::Vector3d> points,
                         std::vector<std::array<Index, 3>>& out);

}  // namespace rectatlas::detail
