// The factor-once solver of include/rectatlas/pde/solver.h.

#include <rectatlas/mesh/error.h>
#include <rectatlas/pde/solver.h>

#include <fmt/format.h>

#include <cmath>

namespace rectatlas::pde {

double implicit_mass(const SurfaceOperators& ops, std::size_t p) {
  const double m = ops.mass[p];
  if (m > 0.0) return m;
  return ops.num_samples() > 0 ? 1e-12 * ops.area / static_cast<double>(ops.num_samples()) : 1.0;
}

Eigen::SparseMatrix<double> implicit_matrix(const SurfaceOperators& ops, double c) {
  if (!std::isfinite(c) || c < 0.0)
    throw UsageError(fmt::format("implicit matrix: the coefficient {} is not a finite c >= 0", c));
  Eigen::SparseMatrix<double> a = ops.stiffness_matrix() * c;
  for (std::size_t p = 0; p < ops.num_samples(); ++p) {
    const auto i = static_cast<Eigen::Index>(p);
    a.coeffRef(i, i) += implicit_mass(ops, p);
  }
  a.makeCompressed();
  return a;
}

PositiveDefiniteSolver::PositiveDefiniteSolver(const Eigen::SparseMatrix<double>& matrix)
    : factor_(std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>()),
      size_(matrix.rows()) {
  if (matrix.rows() != matrix.cols())
    throw MethodError(
        fmt::format("solver: the matrix is {}x{}, not square", matrix.rows(), matrix.cols()));
  factor_->compute(matrix);
  if (factor_->info() != Eigen::Success)
    throw MethodError(fmt::format(
        "solver: the {}x{} matrix could not be factored (not positive definite)", size_, size_));
  // LDLᵀ also factors indefinite matrices; a non-positive pivot means the matrix is not SPD.
  if (size_ > 0 && !(factor_->vectorD().minCoeff() > 0.0))
    throw MethodError(
        fmt::format("solver: the {}x{} matrix is not positive definite (smallest pivot {:.3g})",
                    size_, size_, factor_->vectorD().minCoeff()));
}

PositiveDefiniteSolver::~PositiveDefiniteSolver() = default;
PositiveDefiniteSolver::PositiveDefiniteSolver(PositiveDefiniteSolver&&) noexcept = default;
PositiveDefiniteSolver& PositiveDefiniteSolver::operator=(PositiveDefiniteSolver&&) noexcept =
    default;

Eigen::VectorXd PositiveDefiniteSolver::solve(const Eigen::VectorXd& rhs) const {
  if (rhs.size() != size_)
    throw UsageError(fmt::format("solver: the right-hand side has {} entries, the matrix {}",
                                 rhs.size(), size_));
  return factor_->solve(rhs);
}

}  // namespace rectatlas::pde
