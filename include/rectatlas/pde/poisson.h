#pragma once
//! \file poisson.h
//! \brief A x = b over every surface sample of an atlas, A = α·M + K (the intrinsic stiffness
//! and lumped mass of operators.h): the pressure projection of stable fluids on the surface and
//! backward-Euler diffusion steps (Carr et al. 2006, §7). Conjugate gradients preconditioned by
//! one symmetric multigrid V-cycle whose coarsening follows the chart grids (docs/pde.md,
//! "Poisson solver"): set up once, solve every time step.
//!
//! \code
//!   const pde::PoissonSolver poisson(grids.topology, grids.operators);
//!   std::vector<double> p(grids.topology.num_samples(), 0.0);  // warm start: last step's p
//!   const pde::PoissonStats s = poisson.solve(divergence, p);
//! \endcode

#include <rectatlas/pde/operators.h>
#include <rectatlas/pde/topology.h>

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace rectatlas::pde {

struct PoissonOptions {
  double tolerance = 1e-4;   //!< relative residual ||b − A x||₂ / ||b||₂ to stop at
  int max_iterations = 200;  //!< CG iterations at most
  double mass_weight = 0.0;  //!< α in A = α·M + K (0: the Poisson problem, singular; > 0: a
                             //!< backward-Euler diffusion step's matrix, definite)
  //! Degree of the Chebyshev polynomial in D⁻¹A that smooths before and after each coarse
  //! correction (1: damped Jacobi).
  int smoothing_degree = 2;
  //! The Chebyshev polynomial damps the eigenvalues of D⁻¹A in [λ̂ / smoothing_range, λ̂]
  //! (λ̂: 1.1 × a power-iteration estimate of the largest); the rest is the coarse level's.
  double smoothing_range = 8.0;
  //! Coarsening stops at a level with at most this many nodes, which is factored (sparse LDLᵀ).
  std::size_t coarsest_size = 2000;
  int max_levels = 20;  //!< levels at most, the samples' level included
  //! A node whose strongest coupling |A_pq| exceeds this × A_pp stays on the next level (a
  //! sliver of stretched texels, where smoothing and bilinear interpolation both fail); the
  //! isotropic 9-point stencil has 0.125, a fully one-directional one 0.5. 0: none kept.
  double anisotropy_threshold = 0.35;
};

struct PoissonStats {
  int iterations = 0;
  double initial_residual = 0.0;  //!< relative, of the warm start
  double residual = 0.0;          //!< relative, at the end
  bool converged = false;
};

class PoissonSolver {
 public:
  //! Builds the hierarchy (prolongations, Galerkin products Pᵀ A P, smoother bounds) and factors
  //! the coarsest level. Runs in the caller's task arena.
  //! \throws UsageError when the topology and operators have different sample counts or an
  //! option is out of range; MethodError when the coarsest level cannot be factored.
  PoissonSolver(const TexelTopology& topology, const SurfaceOperators& ops,
                const PoissonOptions& options = {});
  ~PoissonSolver();
  PoissonSolver(PoissonSolver&&) noexcept;
  PoissonSolver& operator=(PoissonSolver&&) noexcept;

  //! A x = b; x holds the warm start on entry (e.g. last step's pressure). For α = 0 the part of b
  //! that is not in A's range (its mean over each connected component of the samples) is removed
  //! first, and x's constant per component is irrelevant. Samples whose row of A is zero (their
  //! cells all collapsed) are not in A's range either: their b is ignored and their x set to 0.
  //! The residuals are relative to that projected b; a b that projects to 0 gives x = 0. Runs in
  //! the caller's task arena; bit-identical results on any thread count. Concurrent calls on one
  //! solver are safe (all but one then use scratch of their own).
  //! \throws UsageError when b or x does not have one entry per sample.
  PoissonStats solve(std::span<const double> b, std::span<double> x) const;

  std::size_t num_levels() const;
  //! Nodes per level, the samples first.
  std::vector<std::size_t> level_sizes() const;
  //! Σ over levels of the matrices' entries / the samples' matrix entries.
  double operator_complexity() const;
  //! Connected components of the samples (α = 0: A's null space is their constants).
  std::size_t num_components() const;
  double setup_seconds() const;
  std::size_t num_samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rectatlas::pde
