// Conjugate gradients preconditioned by a multigrid V-cycle (include/rectatlas/pde/poisson.h).
// Every loop runs over fixed chunks of rows and every sum adds the chunks' partial sums in chunk
// order, so the result is the same bit for bit on any thread count.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include "pde/poisson_levels.h"

namespace rectatlas::pde {
namespace {

using poisson::FloatCsr;
using poisson::Hierarchy;
using poisson::kNoComponent;
using poisson::Level;

// Rows per chunk: small enough that two threads share a 13K-node level, large enough that a
// chunk's work dwarfs the task's start.
constexpr std::size_t kChunk = 4096;

std::size_t num_chunks(std::size_t n) { return (n + kChunk - 1) / kChunk; }

// body(begin, end) over the fixed chunks of [0, n), in parallel where there are several.
template <class Fn>
void for_chunks(std::size_t n, Fn&& body) {
  const std::size_t chunks = num_chunks(n);
  if (chunks <= 1) {
    if (n > 0) body(std::size_t{0}, n);
    return;
  }
  mesh::parallel_for<std::size_t>(
      chunks, 1, [&body, n](std::size_t c) { body(c * kChunk, std::min(n, (c + 1) * kChunk)); });
}

// N sums over [0, n): body(begin, end) returns a chunk's; they are added in chunk order.
template <std::size_t N, class Fn>
std::array<double, N> sum_chunks(std::size_t n, std::vector<double>& partial, Fn&& body) {
  const std::size_t chunks = num_chunks(n);
  partial.assign(chunks * N, 0.0);
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    const std::array<double, N> s = body(begin, end);
    std::copy(s.begin(), s.end(),
              partial.begin() + static_cast<std::ptrdiff_t>(begin / kChunk * N));
  });
  std::array<double, N> total{};
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t m = 0; m < N; ++m) total[m] += partial[c * N + m];
  return total;
}

inline float row_times(const FloatCsr& a, std::size_t p, const float* x) {
  float s = 0.0f;
  for (std::uint32_t e = a.row_start[p]; e < a.row_start[p + 1]; ++e)
    s += a.value[e] * x[a.column[e]];
  return s;
}

struct LevelScratch {
  std::vector<float> b, x, r, d, d2;
};

struct Workspace {
  std::vector<LevelScratch> levels;
  std::vector<double> b, r, r_old, z, p, q, partial, component_sum;
  Eigen::VectorXd coarse_rhs;
};

}  // namespace

struct PoissonSolver::Impl {
  // A = α·M + K over the samples in double, for the outer iteration's residuals (a copy: the
  // solver does not depend on the operators' lifetime).
  std::vector<std::uint32_t> row_start, column;
  std::vector<double> value;
  PoissonOptions options;
  Hierarchy hierarchy;
  std::vector<double> component_size;
  double setup_seconds = 0.0;
  mutable std::mutex mutex;
  mutable Workspace cached;

  std::size_t size() const { return row_start.size() - 1; }
  void prepare(Workspace& w) const;
  void remove_component_means(Workspace& w, std::vector<double>& v) const;
  void cycle(Workspace& w, std::size_t l) const;
  void smooth(const Level& level, LevelScratch& s, bool zero_start) const;
  void precondition(Workspace& w) const;
  PoissonStats solve(Workspace& w, std::span<const double> b, std::span<double> x) const;
};

void PoissonSolver::Impl::prepare(Workspace& w) const {
  if (!w.levels.empty()) return;
  const std::size_t n = size();
  for (const Level& level : hierarchy.levels) {
    const std::size_t m = level.a.rows();
    w.levels.push_back({std::vector<float>(m), std::vector<float>(m), std::vector<float>(m),
                        std::vector<float>(m), std::vector<float>(m)});
  }
  for (std::vector<double>* v : {&w.b, &w.r, &w.r_old, &w.z, &w.p, &w.q}) v->assign(n, 0.0);
}

// v minus its mean over each component; 0 outside them (rows of A that are zero). α > 0: only
// the latter.
void PoissonSolver::Impl::remove_component_means(Workspace& w, std::vector<double>& v) const {
  const std::vector<std::uint32_t>& comp = hierarchy.component;
  const std::size_t n = v.size(), nc = hierarchy.num_components;
  if (options.mass_weight > 0.0) {
    for_chunks(n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p)
        if (comp[p] == kNoComponent) v[p] = 0.0;
    });
    return;
  }
  const std::size_t chunks = num_chunks(n);
  w.partial.assign(chunks * nc, 0.0);
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    double* s = w.partial.data() + begin / kChunk * nc;
    for (std::size_t p = begin; p < end; ++p)
      if (comp[p] != kNoComponent) s[comp[p]] += v[p];
  });
  w.component_sum.assign(nc, 0.0);
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t m = 0; m < nc; ++m) w.component_sum[m] += w.partial[c * nc + m];
  for (std::size_t m = 0; m < nc; ++m) w.component_sum[m] /= component_size[m];
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p)
      v[p] = comp[p] == kNoComponent ? 0.0 : v[p] - w.component_sum[comp[p]];
  });
}

// Chebyshev smoothing of A x = b (Saad, "Iterative Methods", Alg. 12.1, Jacobi-scaled): the
// polynomial of the given degree in D⁻¹A that is smallest on [lower, upper]. From x = 0 (before
// the coarse correction) it leaves r = b − A x; from the corrected x it does not need r after.
// The same polynomial before and after keeps the V-cycle symmetric, as CG needs.
void PoissonSolver::Impl::smooth(const Level& level, LevelScratch& s, bool zero_start) const {
  const std::size_t n = level.a.rows();
  const double theta = 0.5 * (level.upper + level.lower), delta = 0.5 * (level.upper - level.lower);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  const auto first = static_cast<float>(1.0 / theta);
  const float* inv = level.inverse_diagonal.data();
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const float r = zero_start ? s.b[p] : s.b[p] - row_times(level.a, p, s.x.data());
      s.r[p] = r;
      s.d[p] = first * inv[p] * r;
      if (zero_start) s.x[p] = 0.0f;
    }
  });
  for (int k = 1; k < options.smoothing_degree; ++k) {
    const double next = 1.0 / (2.0 * sigma - rho);
    const auto c1 = static_cast<float>(next * rho), c2 = static_cast<float>(2.0 * next / delta);
    rho = next;
    for_chunks(n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p) {
        const float r = s.r[p] - row_times(level.a, p, s.d.data());
        s.r[p] = r;
        s.x[p] += s.d[p];
        s.d2[p] = c1 * s.d[p] + c2 * inv[p] * r;
      }
    });
    std::swap(s.d, s.d2);
  }
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      if (zero_start) s.r[p] -= row_times(level.a, p, s.d.data());
      s.x[p] += s.d[p];
    }
  });
}

void PoissonSolver::Impl::cycle(Workspace& w, std::size_t l) const {
  const Level& level = hierarchy.levels[l];
  LevelScratch& s = w.levels[l];
  if (l + 1 == hierarchy.levels.size()) {
    const std::size_t n = s.b.size();
    w.coarse_rhs.resize(static_cast<Eigen::Index>(n));
    for (std::size_t p = 0; p < n; ++p) w.coarse_rhs[static_cast<Eigen::Index>(p)] = s.b[p];
    for (const std::uint32_t p : hierarchy.coarse_pinned) w.coarse_rhs[p] = 0.0;
    const Eigen::VectorXd x = hierarchy.coarse->solve(w.coarse_rhs);
    for (std::size_t p = 0; p < n; ++p)
      s.x[p] = static_cast<float>(x[static_cast<Eigen::Index>(p)]);
    return;
  }
  smooth(level, s, true);
  LevelScratch& c = w.levels[l + 1];
  for_chunks(level.restriction.rows(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) c.b[p] = row_times(level.restriction, p, s.r.data());
  });
  cycle(w, l + 1);
  for_chunks(level.prolongation.rows(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p)
      s.x[p] += row_times(level.prolongation, p, c.x.data());
  });
  smooth(level, s, false);
}

// z = B r: one V-cycle in single precision, z projected as b is.
void PoissonSolver::Impl::precondition(Workspace& w) const {
  LevelScratch& s = w.levels[0];
  const std::size_t n = size();
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) s.b[p] = static_cast<float>(w.r[p]);
  });
  cycle(w, 0);
  for_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) w.z[p] = s.x[p];
  });
  remove_component_means(w, w.z);
}

PoissonStats PoissonSolver::Impl::solve(Workspace& w, std::span<const double> b,
                                        std::span<double> x) const {
  const std::size_t n = size();
  // (A v)_p in double: the outer iteration's residuals are exact to round-off.
  const auto apply = [this](std::size_t p, const double* v) {
    double s = 0.0;
    for (std::uint32_t e = row_start[p]; e < row_start[p + 1]; ++e) s += value[e] * v[column[e]];
    return s;
  };
  std::copy(b.begin(), b.end(), w.b.begin());
  remove_component_means(w, w.b);
  for (std::size_t p = 0; p < n; ++p)
    if (hierarchy.component[p] == kNoComponent) x[p] = 0.0;
  const double b_norm =
      std::sqrt(sum_chunks<1>(n, w.partial, [&](std::size_t begin, std::size_t end) {
        double s = 0.0;
        for (std::size_t p = begin; p < end; ++p) s += w.b[p] * w.b[p];
        return std::array<double, 1>{s};
      })[0]);
  PoissonStats stats;
  if (b_norm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    stats.converged = true;
    return stats;
  }
  double rr = sum_chunks<1>(n, w.partial, [&](std::size_t begin, std::size_t end) {
    double s = 0.0;
    for (std::size_t p = begin; p < end; ++p) {
      w.r[p] = w.b[p] - apply(p, x.data());
      s += w.r[p] * w.r[p];
    }
    return std::array<double, 1>{s};
  })[0];
  stats.initial_residual = stats.residual = std::sqrt(rr) / b_norm;
  double rz_old = 0.0;
  while (stats.residual > options.tolerance && stats.iterations < options.max_iterations) {
    precondition(w);
    // Flexible (Polak–Ribière) β = z·(r − r_old) / (z_old·r_old): the single-precision V-cycle
    // is not exactly a fixed symmetric operator, and this β tolerates that.
    const bool first = stats.iterations == 0;
    const auto [rz, rz_prev] = sum_chunks<2>(n, w.partial, [&](std::size_t begin, std::size_t end) {
      double s = 0.0, t = 0.0;
      for (std::size_t p = begin; p < end; ++p) {
        s += w.r[p] * w.z[p];
        if (!first) t += w.r_old[p] * w.z[p];
      }
      return std::array<double, 2>{s, t};
    });
    const double beta = first ? 0.0 : (rz - rz_prev) / rz_old;
    for_chunks(n, [&](std::size_t begin, std::size_t end) {
      for (std::size_t p = begin; p < end; ++p) w.p[p] = w.z[p] + beta * w.p[p];
    });
    const double pq = sum_chunks<1>(n, w.partial, [&](std::size_t begin, std::size_t end) {
      double s = 0.0;
      for (std::size_t p = begin; p < end; ++p) {
        w.q[p] = apply(p, w.p.data());
        s += w.p[p] * w.q[p];
      }
      return std::array<double, 1>{s};
    })[0];
    if (!(pq > 0.0) || !(rz > 0.0)) break;  // the residual is at round-off: nothing to gain
    const double step = rz / pq;
    rr = sum_chunks<1>(n, w.partial, [&](std::size_t begin, std::size_t end) {
      double s = 0.0;
      for (std::size_t p = begin; p < end; ++p) {
        x[p] += step * w.p[p];
        w.r_old[p] = w.r[p];
        w.r[p] -= step * w.q[p];
        s += w.r[p] * w.r[p];
      }
      return std::array<double, 1>{s};
    })[0];
    rz_old = rz;
    ++stats.iterations;
    stats.residual = std::sqrt(rr) / b_norm;
  }
  stats.converged = stats.residual <= options.tolerance;
  return stats;
}

PoissonSolver::PoissonSolver(const TexelTopology& topology, const SurfaceOperators& ops,
                             const PoissonOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (topology.num_samples() != ops.num_samples())
    throw UsageError(fmt::format("poisson: the topology has {} samples, the operators {}",
                                 topology.num_samples(), ops.num_samples()));
  if (!std::isfinite(options.mass_weight) || options.mass_weight < 0.0)
    throw UsageError(
        fmt::format("poisson: mass_weight {} is not a finite α >= 0", options.mass_weight));
  if (!(options.tolerance > 0.0) || options.max_iterations < 0)
    throw UsageError(fmt::format("poisson: tolerance {} must be > 0 and max_iterations {} >= 0",
                                 options.tolerance, options.max_iterations));
  if (options.smoothing_degree < 1 || !(options.smoothing_range > 1.0) || options.max_levels < 1)
    throw UsageError(fmt::format(
        "poisson: smoothing_degree {} must be >= 1, smoothing_range {} > 1, max_levels {} >= 1",
        options.smoothing_degree, options.smoothing_range, options.max_levels));
  const mesh::Stopwatch clock;
  if (ops.column.size() >= std::numeric_limits<std::uint32_t>::max())
    throw UsageError(fmt::format("poisson: {} matrix entries, more than 32-bit rows can index",
                                 ops.column.size()));
  impl_->options = options;
  impl_->row_start.assign(ops.row_start.begin(), ops.row_start.end());
  impl_->column = ops.column;
  impl_->value = ops.stiffness;
  for (std::size_t p = 0; p < ops.num_samples(); ++p)
    for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e)
      if (ops.column[e] == p) impl_->value[e] += options.mass_weight * ops.mass[p];
  impl_->hierarchy = poisson::build_hierarchy(topology, ops, options);
  impl_->component_size.assign(impl_->hierarchy.num_components, 0.0);
  for (const std::uint32_t c : impl_->hierarchy.component)
    if (c != kNoComponent) impl_->component_size[c] += 1.0;
  impl_->prepare(impl_->cached);
  impl_->setup_seconds = clock.seconds();
}

PoissonSolver::~PoissonSolver() = default;
PoissonSolver::PoissonSolver(PoissonSolver&&) noexcept = default;
PoissonSolver& PoissonSolver::operator=(PoissonSolver&&) noexcept = default;

PoissonStats PoissonSolver::solve(std::span<const double> b, std::span<double> x) const {
  const std::size_t n = impl_->size();
  if (b.size() != n || x.size() != n)
    throw UsageError(fmt::format("poisson: b has {} entries and x {}, the solver has {} samples",
                                 b.size(), x.size(), n));
  std::unique_lock lock(impl_->mutex, std::try_to_lock);
  if (lock.owns_lock()) return impl_->solve(impl_->cached, b, x);
  Workspace own;
  impl_->prepare(own);
  return impl_->solve(own, b, x);
}

std::size_t PoissonSolver::num_levels() const { return impl_->hierarchy.levels.size(); }

std::vector<std::size_t> PoissonSolver::level_sizes() const {
  std::vector<std::size_t> sizes;
  for (const Level& level : impl_->hierarchy.levels) sizes.push_back(level.a.rows());
  return sizes;
}

double PoissonSolver::operator_complexity() const {
  const std::size_t fine = impl_->column.size();
  return fine > 0 ? static_cast<double>(impl_->hierarchy.matrix_entries) / static_cast<double>(fine)
                  : 0.0;
}

std::size_t PoissonSolver::num_components() const { return impl_->hierarchy.num_components; }
double PoissonSolver::setup_seconds() const { return impl_->setup_seconds; }
std::size_t PoissonSolver::num_samples() const { return impl_->size(); }

}  // namespace rectatlas::pde
