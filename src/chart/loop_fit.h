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

// The inverse of that best similarity, applied to a point of `to`'s plane (its preimage in
// `from`'s plane); the point itself when either set has no spread.
Eigen::Vector2d similarity_preimage(const std::vector<Eigen::Vector2d>& from,
                                    const std::vector<Eigen::Vector2d>& to,
                                    const std::vector<double>& weight, const Eigen::Vector2d& x);

}  // namespace rectatlas::chart::detail
