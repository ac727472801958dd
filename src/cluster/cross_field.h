#pragma once
// A smooth cross field (4-direction field) over the faces, following the principal curvature
// directions where those are clear. Phase I can seed its clusters on a lattice along it, their
// squares of eq. (1) along it too (SeedingOptions::lattice_seeds), so that they tile more like a
// grid than a honeycomb.

#include <rectatlas/mesh/mesh.h>

#include <vector>

#include "cluster/growth.h"

namespace rectatlas::cluster::detail {

struct CrossField {
  //! Per face, one of the field's four directions: a unit vector in the face's plane (zero on a
  //! degenerate face).
  std::vector<Eigen::Vector3d> direction;
};

//! The field z (z = e^{4iφ} per face, in a basis along the face's first edge) minimizing
//! Σ_edges w |z_g − r_fg z_f|² + t Σ_f A_f |z_f − q_f|², where r_fg carries a direction across
//! the shared edge (the discrete Levi-Civita connection: the edge keeps its angle), w = |e|² /
//! (A_f + A_g), q_f the face's curvature tensor (Cohen-Steiner and Morvan's edge sum, a mesh
//! boundary edge counted as a right-angled crease, so a flat sheet follows its outline) as a
//! 4-direction over its mean magnitude, and t = (mean edge / smoothing_length)² / mean area: the
//! field follows the curvature over about smoothing_length and is smooth below it. Conjugate
//! gradients on the Hermitian system; deterministic.
CrossField cross_field(const MeshCache& cache, double smoothing_length);

//! Of the field's four directions at f, the one nearest `towards`.
Eigen::Vector3d nearest_direction(const MeshCache& cache, const CrossField& field, Face f,
                                  const Eigen::Vector3d& towards);

//! Where a straight walk on the surface ends: from point p of face f along d (in f's plane) for
//! `length`, unfolding each face it enters about the edge it crosses. `ok` is false when the walk
//! leaves the mesh; `direction` is the walk's direction in the last face.
struct Walk {
  bool ok = false;
  Face face;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
};
Walk walk_straight(const MeshCache& cache, Face f, const Eigen::Vector3d& p,
                   const Eigen::Vector3d& d, double length);

//! The angle in a face's flattening of the field's direction there, times four (the four
//! directions give one value).
double field_angle4(const CrossField& field, const std::array<Eigen::Vector3d, 3>& p, const Uv3& uv,
                    Face f);

}  // namespace rectatlas::cluster::detail
