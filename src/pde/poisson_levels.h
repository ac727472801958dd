#pragma once
// The multigrid hierarchy of the Poisson solver (include/rectatlas/pde/poisson.h): geometric
// coarsening over the chart grids, Galerkin coarse matrices, the smoother's bounds and the
// coarsest level's factorization. Private to src/pde.

#include <rectatlas/pde/poisson.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace rectatlas::pde::poisson {

//! Compressed rows in single precision: the preconditioner only has to be close to A⁻¹, and
//! half the bytes make its sweeps (memory bound) nearly twice as fast.
struct FloatCsr {
  std::vector<std::uint32_t> row_start;  //!< per row, and one past the last
  std::vector<std::uint32_t> column;
  std::vector<float> value;
  std::size_t rows() const { return row_start.empty() ? 0 : row_start.size() - 1; }
};

//! One level of the hierarchy: its matrix, the Jacobi scaling and the Chebyshev interval of its
//! smoother, and the transfers to the next coarser level (empty on the coarsest).
struct Level {
  FloatCsr a;
  std::vector<float> inverse_diagonal;  //!< 1 / A_pp, 0 where A_pp ≤ 0 (such x stays 0)
  double lower = 0.0, upper = 0.0;      //!< Chebyshev interval of D⁻¹A
  FloatCsr prolongation;                //!< rows: this level's nodes; columns: the next's
  FloatCsr restriction;                 //!< the prolongation's transpose
};

constexpr std::uint32_t kNoComponent = std::numeric_limits<std::uint32_t>::max();

struct Hierarchy {
  std::vector<Level> levels;
  //! The coarsest matrix in double, each component's constant pinned at one node when α = 0
  //! (row and column of that node replaced by the identity), and factored.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> coarse;
  std::vector<std::uint32_t> coarse_pinned;  //!< nodes whose right-hand side is set to 0
  //! Per sample, its connected component among the samples whose row of A is not zero;
  //! kNoComponent for the others.
  std::vector<std::uint32_t> component;
  std::size_t num_components = 0;
  std::size_t matrix_entries = 0;  //!< over all levels
};

//! \pre options checked (PoissonSolver's constructor does).
Hierarchy build_hierarchy(const TexelTopology& topology, const SurfaceOperators& ops,
                          const PoissonOptions& options);

}  // namespace rectatlas::pde::poisson
