#include <rectatlas/pde/poisson.h>
#include <cmath>
#include <vector>
namespace rectatlas::pde {
PoissonSolver::PoissonSolver(const TexelTopology&, const SurfaceOperators& ops,
                             const PoissonOptions& o)
    : ops_(&ops), o_(o) {}
PoissonSolver::~PoissonSolver() = default;
PoissonStats PoissonSolver::solve(std::span<const double> bin, std::span<double> x) const {
  const auto& K = *ops_;
  const std::size_t n = K.num_samples();
  std::vector<double> b(bin.begin(), bin.end());
  if (o_.mass_weight == 0.0) {
    double s = 0;
    for (double v : b) s += v;
    s /= double(n);
    for (double& v : b) v -= s;
  }
  auto apply = [&](const std::vector<double>& v, std::vector<double>& out) {
    for (std::size_t p = 0; p < n; ++p) {
      double s = o_.mass_weight * K.mass[p] * v[p];
      for (std::size_t e = K.row_start[p]; e < K.row_start[p + 1]; ++e)
        s += K.stiffness[e] * v[K.column[e]];
      out[p] = s;
    }
  };
  std::vector<double> diag(n, 1.0);
  for (std::size_t p = 0; p < n; ++p) {
    double d = o_.mass_weight * K.mass[p];
    for (std::size_t e = K.row_start[p]; e < K.row_start[p + 1]; ++e)
      if (K.column[e] == p) d += K.stiffness[e];
    diag[p] = d > 0 ? d : 1.0;
  }
  std::vector<double> xv(x.begin(), x.end()), r(n), z(n), pv(n), q(n);
  apply(xv, q);
  double bn = 0;
  for (std::size_t p = 0; p < n; ++p) {
    r[p] = b[p] - q[p];
    bn += b[p] * b[p];
  }
  bn = std::sqrt(bn);
  PoissonStats st;
  if (bn == 0) {
    st.converged = true;
    return st;
  }
  auto dot = [&](auto& a, auto& c) {
    double s = 0;
    for (std::size_t p = 0; p < n; ++p) s += a[p] * c[p];
    return s;
  };
  st.initial_residual = std::sqrt(dot(r, r)) / bn;
  for (std::size_t p = 0; p < n; ++p) z[p] = r[p] / diag[p];
  pv = z;
  double rz = dot(r, z);
  for (int it = 0; it < o_.max_iterations; ++it) {
    st.residual = std::sqrt(dot(r, r)) / bn;
    if (st.residual <= o_.tolerance) {
      st.converged = true;
      break;
    }
    apply(pv, q);
    double a = rz / dot(pv, q);
    for (std::size_t p = 0; p < n; ++p) {
      xv[p] += a * pv[p];
      r[p] -= a * q[p];
    }
    for (std::size_t p = 0; p < n; ++p) z[p] = r[p] / diag[p];
    double rz2 = dot(r, z);
    double be = rz2 / rz;
    rz = rz2;
    for (std::size_t p = 0; p < n; ++p) pv[p] = z[p] + be * pv[p];
    st.iterations = it + 1;
  }
  st.residual = std::sqrt(dot(r, r)) / bn;
  st.converged = st.residual <= o_.tolerance;
  std::copy(xv.begin(), xv.end(), x.begin());
  return st;
}
}  // namespace rectatlas::pde
