#pragma once
// TEMPORARY STUB (replaced by the mg branch)
#include <rectatlas/pde/operators.h>
#include <rectatlas/pde/topology.h>
#include <memory>
#include <span>
namespace rectatlas::pde {
struct PoissonOptions {
  double tolerance = 1e-4;
  int max_iterations = 200;
  double mass_weight = 0.0;
};
struct PoissonStats {
  int iterations = 0;
  double initial_residual = 0.0;
  double residual = 0.0;
  bool converged = false;
};
class PoissonSolver {
 public:
  PoissonSolver(const TexelTopology& topology, const SurfaceOperators& ops,
                const PoissonOptions& options = {});
  ~PoissonSolver();
  PoissonStats solve(std::span<const double> b, std::span<double> x) const;

 private:
  const SurfaceOperators* ops_;
  PoissonOptions o_;
};
}  // namespace rectatlas::pde
