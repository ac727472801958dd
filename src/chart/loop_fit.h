#pragma once
// How far a chart's boundary placed on its rectangle is from a similarity image of the same
// boundary in its Phase I flattening: the corner search of place_corners() scores candidate
// placements with it. A shape-preserving embedding reproduces an affine image of a planar chart
// exactly, so a boundary close to a similarity image of the flattening gives an interior close to
// it too, and low stretch.

#include <Eigen/Core>

#include <vector>

namespace rectatlas::chart::detail {

// min over rotations, scales and translations T of Σ wᵢ |T(fromᵢ) − toᵢ|², divided by
// Σ wᵢ |toᵢ − mean(to)|² (weighted least squares, 2D Procrustes without reflection): 0 when `to`
// is a similarity image of `from`, 1 when no similarity does better than a point. +infinity when
// either set has no spread. The three vectors have equal sizes.
double similarity_residual(const std::vector<Eigen::Vector2d>& from,
                           const std::vector<Eigen::Vector2d>& to,
                           const std::vector<double>& weight);

}  // namespace rectatlas::chart::detail
