#pragma once
//! \file stretch.h
//! \brief Texture stretch of a parameterization, per face and over a mesh (Sander, Snyder,
//! Gortler, Hoppe 2001, "Texture mapping progressive meshes", §3).
//!
//! The map measured is the one from texture space to the surface, S(s, t) = p: its Jacobian
//! columns are S_s = ∂p/∂s and S_t = ∂p/∂t (docs/architecture.md, invariant 5). Its singular values
//! Γ ≥ γ are the largest and smallest lengths on the surface of a unit-length texture vector, so a
//! stretch above 1 means a texel covers more surface than its own area (the surface is
//! under-sampled there) and below 1 that it covers less. An isometry has Γ = γ = L2 = L∞ = 1.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <span>

namespace rectatlas::param {

//! Stretch of one triangle's affine texture→surface map.
struct FaceStretch {
  //! L2 (root-mean-square) stretch sqrt((Γ² + γ²) / 2); +infinity when the UV triangle is flipped
  //! or has zero area.
  double l2 = 0.0;
  //! L∞ (worst-direction) stretch Γ; +infinity when flipped or degenerate in UV.
  double linf = 0.0;
  //! The smallest singular value γ (shortest surface image of a unit texture vector); 0 when
  //! flipped or degenerate in UV.
  double gamma_min = 0.0;
  //! Signed UV area A: positive when the UV triangle is counter-clockwise.
  double uv_area = 0.0;
  //! 3D area A3 (non-negative).
  double surface_area = 0.0;
  //! A < 0: the triangle is mirrored in UV.
  bool flipped = false;
};

//! Stretch of the triangle with 3D corners p[i] and texture coordinates uv[i] = (s, t)ᵢ, in the
//! same corner order. The formula of docs/architecture.md, invariant 5: A = signed UV area,
//! S_s = Σ pᵢ (t_{i+1} − t_{i+2}) / 2A, S_t = Σ pᵢ (s_{i+2} − s_{i+1}) / 2A,
//! a = S_s·S_s, b = S_s·S_t, c = S_t·S_t, Γ, γ = sqrt(((a+c) ± sqrt((a−c)² + 4b²)) / 2).
//! A zero-area 3D triangle with a valid UV triangle has zero stretch. Never throws.
FaceStretch face_stretch(const std::array<Eigen::Vector3d, 3>& p,
                         const std::array<Eigen::Vector2d, 3>& uv);

//! Stretch over a whole parameterization (docs/architecture.md, invariant 5).
struct StretchSummary {
  //! Mesh L2 stretch sqrt(Σ L2² A3 / Σ A3), measured after the UV coordinates are scaled so that
  //! the total UV area equals the total surface area. Scaling UV by k divides every face's L2 by
  //! k, so with k = sqrt(Σ A3 / Σ A) this is the unscaled value times sqrt(Σ A / Σ A3); no UV
  //! is modified. +infinity when a face of positive surface area is flipped or degenerate in UV.
  //! 1 exactly for an isometry (up to scale); ≥ 1 always (Sander et al.: the minimum is 1).
  double l2 = 0.0;
  //! Stretch efficiency SE = 1 / l2² in [0, 1]; 0 when l2 is infinite.
  double efficiency = 0.0;
  //! Largest per-face L∞ after the same normalization (+infinity as for l2).
  double max_linf = 0.0;
  //! Number of faces with negative UV area.
  std::size_t flipped = 0;
};

//! stretch_summary() over faces given one at a time, for any subset of a parameterization (one
//! chart, say): add() each face's stretch, then summary().
class StretchSums {
 public:
  void add(const FaceStretch& fs);
  StretchSummary summary() const;

 private:
  double l2sq_area_ = 0.0;  // Σ L2² A3, before normalization
  double area3_ = 0.0;      // Σ A3
  double area_uv_ = 0.0;    // Σ A (signed)
  double max_linf_ = 0.0;
  bool infinite_ = false;
  std::size_t flipped_ = 0;
};

//! Summary over faces f: p[f] and uv[f] are the corners of face f as in face_stretch().
//! Faces of zero surface area cover nothing and are left out of l2 and max_linf (they still count
//! in flipped). An empty input, or one of zero total surface or UV area, gives l2 = +infinity and
//! efficiency 0. Linear time, no allocation.
//! \throws UsageError when p and uv differ in size.
StretchSummary stretch_summary(std::span<const std::array<Eigen::Vector3d, 3>> p,
                               std::span<const std::array<Eigen::Vector2d, 3>> uv);

}  // namespace rectatlas::param
