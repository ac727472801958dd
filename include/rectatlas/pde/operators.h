#pragma once
//! \file operators.h
//! \brief Intrinsic operators on the chart grids, from the metric g = JᵀJ of the sampled surface
//! (not the texel grid's flat metric): per-sample areas, the Laplace–Beltrami operator as an
//! assembled sparse matrix over the surface sample ids and as a 9-point stencil on the grids,
//! gradient and divergence.
//!
//! Discretization (docs/pde.md): every texel cell [i, i+1] × [j, j+1] of every chart is split
//! into two triangles along one of its diagonals, each a linear element exact for its own metric
//! g = JᵀJ (J from its edges, so g holds the cross term g₁₂); a cell close to a rectangle takes
//! the mean of its two splittings, a sheared one its Delaunay splitting, a non-convex one the
//! splitting that does not fold. The stiffness K = Σ_cells ∫ ∇φᵀ (√det g · g⁻¹) ∇φ du dv is
//! symmetric positive semi-definite with zero row sums, and the lumped mass M_p is a third of
//! the triangle areas at p. The Laplace–Beltrami operator is L = −M⁻¹K: symmetric in the M inner
//! product, negative semi-definite, and Σ M·(L f) = 0, so explicit diffusion conserves Σ M f
//! exactly up to round-off. Cells of every chart count once, so extraordinary vertices (any
//! valence) and the mesh boundary (natural Neumann) need no special case in K.

#include <rectatlas/pde/halo.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace rectatlas::pde {

//! K and M over the surface sample ids, K in compressed rows (sorted columns, diagonal included).
struct SurfaceOperators {
  std::vector<std::size_t> row_start;  //!< per sample, and one past the last
  std::vector<std::uint32_t> column;   //!< sample ids (at most 2³² − 1 samples)
  std::vector<double> stiffness;       //!< K's entries
  std::vector<double> mass;            //!< M per sample
  double area = 0.0;                   //!< Σ M
  //! Cells with no usable splitting (a triangle of each collapsed, √det g below 1e-12 ×
  //! |x_u|² + |x_v|², or both splittings folded): they add neither stiffness nor area.
  std::size_t degenerate_cells = 0;
  //! An upper bound of L's largest eigenvalue in magnitude (Gershgorin: max over p of
  //! (K_pp + Σ_q |K_pq|) / M_p): explicit Euler steps of f_t = D·L f are stable for
  //! dt ≤ 2 / (D · max_rate).
  double max_rate = 0.0;

  std::size_t num_samples() const { return mass.size(); }
  //! Σ_q |K_pq| (K_pp ≥ 0 among them): M_p times p's Gershgorin bound of L's spectrum.
  double row_bound(std::size_t p) const;
  //! K as an Eigen matrix (column major; K is symmetric).
  Eigen::SparseMatrix<double> stiffness_matrix() const;
  //! L f = −M⁻¹ K f for one value per sample (0 where M is 0).
  Eigen::VectorXd laplacian(const Eigen::VectorXd& f) const;
};

//! Selective mass scaling, as explicit structural dynamics does it: per sample, M_p, or where
//! that is smaller the mass c · row_bound(p) / (2 · margin) that makes forward Euler for
//! f_t = D L f stable at step dt, with c = D · dt. L' = −M'⁻¹K stays symmetric in M', negative
//! semi-definite and conserves Σ M' f; a scaled sample only responds more slowly.
std::vector<double> stable_mass(const SurfaceOperators& ops, double c, double margin = 0.9);

//! The operators of the surface sampled at `positions` (one per slot; only the cores are read).
SurfaceOperators surface_operators(const TexelTopology& topology,
                                   const ChartField<Eigen::Vector3d>& positions);

//! L as a 9-point stencil on the grids: per core slot, the weights −K_pq / M_p of its eight grid
//! neighbours (halo slots included) where the row of K at p is those neighbours; the samples
//! whose row is not (a star of valence 5 or more) are done from the rows of K instead.
template <class S>
struct LaplaceStencil {
  std::shared_ptr<const GridLayout> layout;
  //! weights[d][slot], neighbour d in the order (−1,−1) (0,−1) (1,−1) (−1,0) (1,0) (−1,1)
  //! (0,1) (1,1); 0 in the halo and padding.
  std::array<std::vector<S>, 8> weights;
  std::vector<std::size_t> irregular_slot;  //!< core slots done from K's rows
  std::vector<std::size_t> irregular_sample;
  std::size_t irregular_samples = 0;  //!< distinct samples among them
};

//! `mass`, when not empty, replaces ops.mass as the M of −K_pq / M_p (one per sample: e.g. a
//! mass-scaled one, reaction_diffusion.h).
template <class S>
LaplaceStencil<S> laplace_stencil(const TexelTopology& topology, const HaloPlan& plan,
                                  const SurfaceOperators& ops, std::span<const double> mass = {});

//! out = L in on every core slot, every copy of a sample the same (sync()ed); the halo of `in`
//! must be exchanged and its shared copies equal. The halo of `out` is left as it was. Runs in
//! the caller's task arena.
template <class S>
void apply_laplacian(const LaplaceStencil<S>& stencil, const HaloPlan& plan,
                     const SurfaceOperators& ops, const ChartField<S>& in, ChartField<S>& out);

//! The metric at each core slot from central differences of the positions (one-sided where the
//! halo has no sample): g₁₁, g₁₂, g₂₂ and √det g per slot.
struct SampleMetric {
  std::shared_ptr<const GridLayout> layout;
  std::vector<Eigen::Vector4d> g;  //!< (g₁₁, g₁₂, g₂₂, √det g) per slot; zero outside the core
};
//! \pre positions exchanged (halo ≥ 1).
SampleMetric sample_metric(const ChartField<Eigen::Vector3d>& positions);

//! ∇f at every core slot as texel-frame components (grad^a = g^{ab} ∂_b f, central
//! differences); \pre f exchanged.
ChartField<Eigen::Vector2d> gradient(const SampleMetric& metric, const ChartField<double>& f);
//! div V = (1/√det g) ∂_a(√det g V^a) at every core slot (central differences);
//! \pre V exchanged as a tangent field.
ChartField<double> divergence(const SampleMetric& metric, const HaloPlan& plan,
                              const ChartField<Eigen::Vector2d>& v);

}  // namespace rectatlas::pde
