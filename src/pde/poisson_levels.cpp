// The Poisson solver's hierarchy (src/pde/poisson_levels.h): geometric coarsening over the
// chart grids, Galerkin products, Chebyshev bounds and the coarsest factorization.

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pde/poisson_levels.h"

namespace rectatlas::pde::poisson {
namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Every chart's grid of node ids at one level: chart k holds nodes (i, j), 0 ≤ i ≤ width[k],
// 0 ≤ j ≤ height[k], at first[k] + j·(width[k] + 1) + i. A node shared by charts (a border
// sample at level 0) is in each of their grids.
struct ChartNodes {
  std::vector<std::int64_t> width, height;
  std::vector<std::size_t> first;  // per chart, and one past the last
  std::vector<std::uint32_t> node;
  std::size_t num_nodes = 0;
};

ChartNodes sample_nodes(const TexelTopology& t) {
  ChartNodes g;
  for (const chart::ChartRectangle& r : t.rectangles) {
    g.width.push_back(r.width);
    g.height.push_back(r.height);
  }
  g.first = t.first_local;
  g.node.reserve(t.sample_of_local.size());
  for (const std::size_t s : t.sample_of_local) g.node.push_back(static_cast<std::uint32_t>(s));
  g.num_nodes = t.num_samples();
  return g;
}

struct Coarsened {
  ChartNodes grids;
  RowMatrix prolongation;  // fine nodes × coarse nodes
};

// The next level: per chart the grid positions (2a, 2b). A node is coarse where any of its copies
// is at such a position (border samples may be even in one chart and odd in the other: the
// coarse level keeps them then, so that no chart's grid loses its even positions). A coarse node
// injects; any other interpolates bilinearly from the even neighbours in the chart of its first
// copy, renormalized where a neighbour is beyond the chart's last row or column.
Coarsened coarsen(const ChartNodes& fine, const RowMatrix& a, double threshold) {
  const std::size_t n = fine.num_nodes;
  std::vector<std::uint32_t> coarse_id(n, kNone);
  std::vector<std::size_t> first_copy(n, fine.node.size());
  std::vector<std::uint32_t> first_chart(n, 0);
  std::vector<char> coarse(n, 0);
  const std::size_t charts = fine.width.size();
  for (std::size_t k = 0; k < charts; ++k) {
    const std::int64_t w = fine.width[k], h = fine.height[k];
    for (std::int64_t j = 0; j <= h; ++j)
      for (std::int64_t i = 0; i <= w; ++i) {
        const std::size_t at = fine.first[k] + static_cast<std::size_t>(j * (w + 1) + i);
        const std::uint32_t v = fine.node[at];
        if (first_copy[v] == fine.node.size()) {
          first_copy[v] = at;
          first_chart[v] = static_cast<std::uint32_t>(k);
        }
        if (i % 2 == 0 && j % 2 == 0) coarse[v] = 1;
      }
  }
  // Nodes that no grid holds any more (kept below) stay; so do nodes coupled to one neighbour
  // far more strongly than to the rest (a sliver of stretched texels): no point smoother damps
  // their error across the weak direction, and bilinear interpolation does not represent it.
  for (std::size_t v = 0; v < n; ++v) {
    if (first_copy[v] == fine.node.size()) coarse[v] = 1;
    if (coarse[v] || !(threshold > 0.0)) continue;
    double diag = 0.0, strongest = 0.0;
    for (RowMatrix::InnerIterator it(a, static_cast<Eigen::Index>(v)); it; ++it) {
      if (it.col() == static_cast<Eigen::Index>(v))
        diag = it.value();
      else
        strongest = std::max(strongest, std::abs(it.value()));
    }
    if (strongest > threshold * diag) coarse[v] = 1;
  }
  Coarsened c;
  std::uint32_t count = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (coarse[v]) coarse_id[v] = count++;
  c.grids.num_nodes = count;
  c.grids.first.push_back(0);
  for (std::size_t k = 0; k < charts; ++k) {
    const std::int64_t w = fine.width[k], wc = w / 2, hc = fine.height[k] / 2;
    c.grids.width.push_back(wc);
    c.grids.height.push_back(hc);
    for (std::int64_t b = 0; b <= hc; ++b)
      for (std::int64_t a = 0; a <= wc; ++a)
        c.grids.node.push_back(coarse_id[fine.node[fine.first[k] + static_cast<std::size_t>(
                                                                       2 * b * (w + 1) + 2 * a)]]);
    c.grids.first.push_back(c.grids.node.size());
  }
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(2 * n);
  for (std::size_t v = 0; v < n; ++v) {
    const int row = static_cast<int>(v);
    if (coarse[v]) {
      entries.emplace_back(row, static_cast<int>(coarse_id[v]), 1.0);
      continue;
    }
    const std::size_t k = first_chart[v];
    const std::int64_t w = fine.width[k], h = fine.height[k];
    const auto off = static_cast<std::int64_t>(first_copy[v] - fine.first[k]);
    const std::int64_t i = off % (w + 1), j = off / (w + 1);
    // The even neighbours along one axis: the position itself when even, else both sides that
    // are on the grid (an odd position always has the one below it).
    const auto even = [](std::int64_t x, std::int64_t last) {
      std::array<std::int64_t, 2> e{x, -1};
      if (x % 2 != 0) e = {x - 1, x + 1 <= last ? x + 1 : -1};
      return e;
    };
    const auto xs = even(i, w), ys = even(j, h);
    const double weight =
        1.0 / (static_cast<double>(xs[1] >= 0 ? 2 : 1) * static_cast<double>(ys[1] >= 0 ? 2 : 1));
    for (const std::int64_t y : ys)
      for (const std::int64_t x : xs) {
        if (x < 0 || y < 0) continue;
        const std::uint32_t u =
            fine.node[fine.first[k] + static_cast<std::size_t>(y * (w + 1) + x)];
        entries.emplace_back(row, static_cast<int>(coarse_id[u]), weight);
      }
  }
  c.prolongation.resize(static_cast<int>(n), static_cast<int>(count));
  c.prolongation.setFromTriplets(entries.begin(), entries.end());
  return c;
}

// α·M + K over the samples.
RowMatrix sample_matrix(const SurfaceOperators& ops, double alpha) {
  const std::size_t n = ops.num_samples();
  RowMatrix a(static_cast<int>(n), static_cast<int>(n));
  a.resizeNonZeros(static_cast<Eigen::Index>(ops.column.size()));
  for (std::size_t p = 0; p <= n; ++p) a.outerIndexPtr()[p] = static_cast<int>(ops.row_start[p]);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e) {
      a.innerIndexPtr()[e] = static_cast<int>(ops.column[e]);
      a.valuePtr()[e] = ops.stiffness[e] + (ops.column[e] == p ? alpha * ops.mass[p] : 0.0);
    }
  return a;
}

FloatCsr to_float(const RowMatrix& a) {
  FloatCsr f;
  f.row_start.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
  f.column.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
  f.value.reserve(static_cast<std::size_t>(a.nonZeros()));
  for (Eigen::Index e = 0; e < a.nonZeros(); ++e)
    f.value.push_back(static_cast<float>(a.valuePtr()[e]));
  return f;
}

Eigen::VectorXd diagonal(const RowMatrix& a) { return a.diagonal(); }

// Connected components of A's graph among the nodes with a positive diagonal, numbered in the
// order of their lowest node; kNoComponent for the others.
std::vector<std::uint32_t> components(const RowMatrix& a, std::size_t& count) {
  const auto n = static_cast<std::size_t>(a.rows());
  const Eigen::VectorXd d = diagonal(a);
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&parent](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (std::size_t p = 0; p < n; ++p) {
    if (!(d[static_cast<Eigen::Index>(p)] > 0.0)) continue;
    for (RowMatrix::InnerIterator it(a, static_cast<Eigen::Index>(p)); it; ++it) {
      const auto q = static_cast<std::size_t>(it.col());
      if (q == p || it.value() == 0.0 || !(d[it.col()] > 0.0)) continue;
      const std::uint32_t rp = find(static_cast<std::uint32_t>(p)),
                          rq = find(static_cast<std::uint32_t>(q));
      if (rp != rq) parent[std::max(rp, rq)] = std::min(rp, rq);
    }
  }
  std::vector<std::uint32_t> id(n, kNoComponent), of_root(n, kNoComponent);
  count = 0;
  for (std::size_t p = 0; p < n; ++p) {
    if (!(d[static_cast<Eigen::Index>(p)] > 0.0)) continue;
    const std::uint32_t r = find(static_cast<std::uint32_t>(p));
    if (of_root[r] == kNoComponent) of_root[r] = static_cast<std::uint32_t>(count++);
    id[p] = of_root[r];
  }
  return id;
}

// 1.1 × the largest eigenvalue of D⁻¹A by power iteration (the Rayleigh quotient of
// D^{-1/2} A D^{-1/2}, which is below the eigenvalue: hence the margin), from a fixed
// pseudo-random start so that the bound never depends on anything but A.
double largest_eigenvalue(const RowMatrix& a, const Eigen::VectorXd& d,
                          const Eigen::VectorXd& inverse_diagonal) {
  const Eigen::Index n = a.rows();
  Eigen::VectorXd v(n);
  for (Eigen::Index p = 0; p < n; ++p) {
    const std::uint32_t hash = static_cast<std::uint32_t>(p) * 2654435761u + 12345u;
    v[p] = inverse_diagonal[p] > 0.0 ? static_cast<double>(hash >> 8) / 16777216.0 - 0.5 : 0.0;
  }
  double lambda = 0.0;
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd av = a * v;
    const double vav = v.dot(av), vdv = v.cwiseProduct(v).dot(d);
    if (!(vdv > 0.0)) break;
    lambda = vav / vdv;
    v = inverse_diagonal.cwiseProduct(av);
    const double norm = v.norm();
    if (!(norm > 0.0)) break;
    v /= norm;
  }
  return 1.1 * lambda;
}

// The coarsest matrix with the pinned nodes' rows and columns replaced by the identity, factored.
void factor_coarsest(const RowMatrix& a, double alpha, Hierarchy& h) {
  const auto n = static_cast<std::size_t>(a.rows());
  const Eigen::VectorXd d = diagonal(a);
  std::size_t count = 0;
  const std::vector<std::uint32_t> comp = components(a, count);
  std::vector<char> pinned(n, 0);
  if (alpha == 0.0) {
    // One node per component, its largest diagonal (first of equals): A's null space there is
    // the component's constant, which the pin fixes.
    std::vector<std::size_t> best(count, n);
    for (std::size_t p = 0; p < n; ++p)
      if (comp[p] != kNoComponent &&
          (best[comp[p]] == n ||
           d[static_cast<Eigen::Index>(p)] > d[static_cast<Eigen::Index>(best[comp[p]])]))
        best[comp[p]] = p;
    for (const std::size_t p : best) pinned[p] = 1;
  }
  for (std::size_t p = 0; p < n; ++p)
    if (comp[p] == kNoComponent) pinned[p] = 1;
  std::vector<Eigen::Triplet<double, int>> entries;
  for (std::size_t p = 0; p < n; ++p) {
    if (pinned[p]) {
      entries.emplace_back(static_cast<int>(p), static_cast<int>(p), 1.0);
      h.coarse_pinned.push_back(static_cast<std::uint32_t>(p));
      continue;
    }
    for (RowMatrix::InnerIterator it(a, static_cast<Eigen::Index>(p)); it; ++it)
      if (!pinned[static_cast<std::size_t>(it.col())])
        entries.emplace_back(static_cast<int>(p), static_cast<int>(it.col()), it.value());
  }
  Eigen::SparseMatrix<double> m(static_cast<int>(n), static_cast<int>(n));
  m.setFromTriplets(entries.begin(), entries.end());
  h.coarse = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(m);
  if (h.coarse->info() != Eigen::Success || (n > 0 && !(h.coarse->vectorD().minCoeff() > 0.0)))
    throw MethodError(fmt::format(
        "poisson: the coarsest level ({} nodes) could not be factored (not positive definite)", n));
}

}  // namespace

Hierarchy build_hierarchy(const TexelTopology& topology, const SurfaceOperators& ops,
                          const PoissonOptions& options) {
  Hierarchy h;
  RowMatrix a = sample_matrix(ops, options.mass_weight);
  h.component = components(a, h.num_components);
  ChartNodes grids = sample_nodes(topology);
  for (;;) {
    Level level;
    const Eigen::VectorXd d = diagonal(a);
    Eigen::VectorXd inverse(d.size());
    for (Eigen::Index p = 0; p < d.size(); ++p) inverse[p] = d[p] > 0.0 ? 1.0 / d[p] : 0.0;
    level.a = to_float(a);
    level.inverse_diagonal.assign(inverse.data(), inverse.data() + inverse.size());
    h.matrix_entries += static_cast<std::size_t>(a.nonZeros());
    const bool last = grids.num_nodes <= options.coarsest_size ||
                      static_cast<int>(h.levels.size()) + 1 >= options.max_levels;
    Coarsened next;
    // A level that keeps most of its nodes (charts already a texel or two across) costs more
    // than its factorization would save.
    if (!last) next = coarsen(grids, a, options.anisotropy_threshold);
    if (last || 4 * next.grids.num_nodes > 3 * grids.num_nodes) {
      factor_coarsest(a, options.mass_weight, h);
      h.levels.push_back(std::move(level));
      break;
    }
    level.upper = largest_eigenvalue(a, d, inverse);
    level.lower = level.upper / options.smoothing_range;
    RowMatrix coarse = RowMatrix(next.prolongation.transpose()) * RowMatrix(a * next.prolongation);
    coarse = 0.5 * (coarse + RowMatrix(coarse.transpose()));
    level.prolongation = to_float(next.prolongation);
    level.restriction = to_float(RowMatrix(next.prolongation.transpose()));
    h.levels.push_back(std::move(level));
    a.swap(coarse);
    grids = std::move(next.grids);
  }
  return h;
}

}  // namespace rectatlas::pde::poisson
