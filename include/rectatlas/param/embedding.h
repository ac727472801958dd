#pragma once
//! \file embedding.h
//! \brief Convex-combination ("spring") embedding of a topological disk into the plane with its
//! boundary fixed on a convex polygon: Tutte 1963, Floater 1997 ("Parametrization and smooth
//! approximation of surface triangulations", shape-preserving weights), Floater 2003 ("Mean
//! value coordinates"). Phase II of Carr et al. 2006, §5.3, embeds every chart this way into its
//! rectangle before the stretch optimization of §5.4.
//!
//! Each interior vertex is placed at a convex combination Σ λ_ij u_j of its neighbours
//! (λ_ij ≥ 0, Σ_j λ_ij = 1); the boundary is fixed. That is one sparse linear system in the
//! interior vertices, solved for both coordinates at once.
//!
//! Guarantee (Tutte; Floater 1997 Thm. and Floater 2003, "One-to-one piecewise linear mappings
//! over triangulations"): with the boundary on a convex polygon and positive weights, the map is
//! one-to-one — no flipped triangle — except where an interior edge joins two boundary vertices
//! on the same straight side of the polygon. The region such an edge cuts off has its whole
//! boundary on one line, so its triangles collapse to zero area (the "crossing edges" of §5.3).
//! The caller must split those edges first (insert a vertex on them); this function does not
//! modify the mesh, it reports the collapsed faces in EmbeddingResult::degenerate.

#include <rectatlas/mesh/handle.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

namespace rectatlas::param {

//! How the convex-combination weights of an interior vertex are computed from its 3D one-ring.
enum class EmbeddingWeights {
  //! Floater 1997: the one-ring is flattened by the geodesic polar map (lengths kept, angles
  //! scaled to sum 2π) and the vertex's barycentric coordinates in the star triangles that
  //! contain it are averaged. Reproduces planar meshes (linear precision); positive.
  kShapePreserving,
  //! Floater 2003: λ_j ∝ (tan(α_{j−1}/2) + tan(α_j/2)) / |p_j − p|, α from the 3D angles at the
  //! vertex. Linear precision on planar meshes; positive; smooth in the positions.
  kMeanValue,
  //! Tutte 1963: λ_j = 1 / valence. Ignores the geometry; symmetric, solved by Cholesky.
  kUniform,
};

struct EmbeddingOptions {
  //! Weight formula (see EmbeddingWeights).
  EmbeddingWeights weights = EmbeddingWeights::kShapePreserving;
  //! Check that boundary_uv is a convex, counter-clockwise, simple polygon (collinear points
  //! allowed, as on a rectangle's sides) and throw UsageError if not. false skips the check:
  //! the solve still runs but the no-flip guarantee is void.
  bool require_convex_boundary = true;
  //! Relative tolerance of the convexity check: a turn is reflex when its cross product is below
  //! −tolerance × |e_prev| |e_next| (the sine of the turning angle). 0: exact.
  double convexity_tolerance = 1e-9;
  //! A face is reported degenerate when its signed UV area ≤ this × the polygon's area
  //! (a ratio, so independent of the UV unit). 0: only faces of zero or negative area.
  double degenerate_area_ratio = 1e-12;
  //! The solve is accepted when max_i |u_i − Σ_j λ_ij u_j| ≤ this × the polygon's bounding-box
  //! diagonal; otherwise MethodError. ≤ 0 disables the check.
  double max_relative_residual = 1e-8;
  //! Optional per-vertex divisors for the weights, for the stretch relaxation of Yoshizawa,
  //! Belyaev, Seidel 2004 (§5.4): λ_ij is divided by neighbor_divisor[j] and the row is then
  //! renormalized, so the combination stays convex. Empty: none. Otherwise one positive finite
  //! value per vertex of the disk (UsageError if not).
  std::vector<double> neighbor_divisor;
};

struct EmbeddingResult {
  //! Per vertex of the disk (indexed by Vertex::idx()): its UV. Boundary vertices get exactly
  //! their boundary_uv.
  std::vector<Eigen::Vector2d> uv;
  //! Faces whose UV area is ≤ degenerate_area_ratio × polygon area (collapsed by crossing edges,
  //! or flipped when the guarantee's preconditions were not met), in increasing face order.
  std::vector<Face> degenerate;
  //! Faces of the degenerate list whose UV area is negative beyond the same tolerance.
  std::size_t flipped = 0;
  //! Number of interior vertices (unknowns per coordinate).
  std::size_t interior_vertices = 0;
  //! Interior vertices whose 3D one-ring could not give the chosen weights (zero-length edges,
  //! zero angle sum, a polar-map sector of π or more): they use mean-value weights, or uniform
  //! ones if those fail too.
  std::size_t fallback_vertices = 0;
  //! Non-zeros of the system matrix.
  std::size_t nonzeros = 0;
  //! Achieved max_i |u_i − Σ_j λ_ij u_j| divided by the polygon's bounding-box diagonal.
  double residual = 0.0;
  //! true when the system was symmetric and solved by Eigen::SimplicialLDLT (uniform weights
  //! without divisors); false when Eigen::SparseLU solved it.
  bool cholesky = false;
  //! Wall-clock time of the whole call.
  double seconds = 0.0;
};

//! Embeds the topological disk `disk` with boundary[i] fixed at boundary_uv[i].
//! \pre `disk` is connected, has one boundary loop and Euler characteristic 1 (a disk), and has
//! no isolated vertex.
//! \param boundary every boundary vertex exactly once, in counter-clockwise loop order: the
//! order of the mesh's faces, i.e. the half-edge boundary[i] → boundary[i+1] lies in a face.
//! Any starting vertex.
//! \param boundary_uv their positions: a convex counter-clockwise polygon (see
//! EmbeddingOptions::require_convex_boundary); consecutive positions must differ.
//! The system matrix I − Λ over interior vertices is an irreducibly diagonally dominant
//! M-matrix, hence non-singular. It is not symmetric for the shape-preserving and mean-value
//! weights (λ_ij ≠ λ_ji), so Eigen::SparseLU solves it (AMD fill-reducing order on its
//! symmetric pattern, diagonal pivots preferred); uniform weights give the symmetric positive
//! definite graph Laplacian, solved by the cheaper Eigen::SimplicialLDLT.
//! Deterministic: the same input gives bit-identical output.
//! \throws UsageError when the sizes differ, fewer than 3 boundary vertices are given, a vertex
//! is out of range or repeated, the list is not the mesh's boundary loop in counter-clockwise
//! order, the mesh is not a disk, a coordinate is not finite, the polygon is not convex (when
//! checked) or a divisor is invalid.
//! \throws MethodError when the factorization fails or the residual check fails.
EmbeddingResult embed_disk(const Mesh& disk, std::span<const Vertex> boundary,
                           std::span<const Eigen::Vector2d> boundary_uv,
                           const EmbeddingOptions& options = {});

}  // namespace rectatlas::param
