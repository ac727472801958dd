#pragma once
//! \file solver.h
//! \brief Factor once, solve many: the sparse direct solver behind implicit steps (M + c·K) and,
//! for the fluids to come, Poisson problems over the surface sample ids. In the style of
//! geometry-central's PositiveDefiniteSolver: build it from the matrix, then call solve() as often
//! as needed; the factorization is kept.
//!
//! \code
//!   const pde::SurfaceOperators& ops = grids.operators;
//!   pde::PositiveDefiniteSolver implicit(pde::implicit_matrix(ops, dt * D));
//!   // backward Euler: (M + dt·D·K) f' = M f
//!   Eigen::VectorXd next = implicit.solve(Eigen::Map<const Eigen::VectorXd>(
//!       ops.mass.data(), ops.mass.size()).cwiseProduct(current));
//! \endcode

#include <rectatlas/pde/operators.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <memory>

namespace rectatlas::pde {

//! M_p, or 1e-12 × the mean mass for a sample whose cells all collapsed (no mass, no stiffness):
//! the mass implicit_matrix() puts on the diagonal, so that it is definite and such a sample
//! keeps its value.
double implicit_mass(const SurfaceOperators& ops, std::size_t p);

//! M + c·K over the surface sample ids (M the lumped mass, implicit_mass(), as a diagonal): the
//! matrix of a backward-Euler diffusion step f_t = D·L f with c = dt·D. Symmetric positive
//! definite for c ≥ 0. \throws UsageError when c is negative or not finite.
Eigen::SparseMatrix<double> implicit_matrix(const SurfaceOperators& ops, double c);

//! A symmetric positive definite matrix factored once (Eigen's SimplicialLDLT, fill-reducing
//! AMD ordering); solve() then costs two triangular sweeps.
class PositiveDefiniteSolver {
 public:
  //! \throws MethodError when the matrix is not square or the factorization fails (the matrix is
  //! not positive definite).
  explicit PositiveDefiniteSolver(const Eigen::SparseMatrix<double>& matrix);
  ~PositiveDefiniteSolver();
  PositiveDefiniteSolver(PositiveDefiniteSolver&&) noexcept;
  PositiveDefiniteSolver& operator=(PositiveDefiniteSolver&&) noexcept;

  //! x with A x = rhs. \throws UsageError when rhs has the wrong size.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  Eigen::Index size() const { return size_; }

 private:
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> factor_;
  Eigen::Index size_ = 0;
};

}  // namespace rectatlas::pde
