// Q1 stiffness and lumped mass over the texel cells (include/rectatlas/pde/operators.h), the
// 9-point stencil taken from K's rows, and the per-sample metric, gradient and divergence.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/operators.h>

#include <Eigen/Geometry>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "pde/cell_element.h"

namespace rectatlas::pde {
namespace {

using Eigen::Vector3d;
// The spread, in cotangent units, over which a cell goes from its Delaunay splitting alone to the
// mean of both (measured on the sphere(24, 12) atlas: 0.5, 1 and 2 are within 5% of each other
// in L2; 0.01, the Delaunay diagonal alone, is 25% worse at 128 texels; the plain mean fails).
constexpr double kTau = 1.0;

}  // namespace

namespace detail {
namespace {

// Adds the linear element of the texel triangle with corners c[0..2] (indices into the cell),
// gradients grad[n] of their hat functions in texel units, and texel Jacobian columns xu, xv.
void add_triangle(CellElement& cell, const std::array<int, 3>& c,
                  const std::array<std::array<double, 2>, 3>& grad, const Vector3d& xu,
                  const Vector3d& xv) {
  const double g11 = xu.squaredNorm(), g12 = xu.dot(xv), g22 = xv.squaredNorm();
  const double root = xu.cross(xv).norm();
  if (!(root > 1e-12 * (g11 + g22))) {
    cell.degenerate = true;
    return;
  }
  // ½ √det g · ∇φᵀ g⁻¹ ∇φ: the triangle is half a texel.
  const double s = 0.5 / root;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const auto& p = grad[a];
      const auto& q = grad[b];
      cell.k[c[a]][c[b]] +=
          s * (g22 * p[0] * q[0] - g12 * (p[0] * q[1] + p[1] * q[0]) + g11 * p[1] * q[1]);
    }
    cell.mass[c[a]] += 0.5 * root / 3.0;
  }
}

double cot(const Vector3d& a, const Vector3d& b) { return a.dot(b) / a.cross(b).norm(); }

}  // namespace

// A texel cell's stiffness and lumped mass over its corners 00, 10, 01, 11, from its two
// splittings into triangles, each triangle's linear element exact for its own metric g = JᵀJ
// (J from its two edges along the texel axes). Linear elements reproduce linear functions on any
// planar cell (the patch test), which the bilinear element with a one-point metric does not on a
// non-parallelogram cell. Where the cell is close to a rectangle the two splittings are averaged,
// so that its matrix favours neither diagonal; where it is not, the Delaunay splitting (the
// diagonal whose opposite angles have the larger cotangent sum) takes over, because the other one
// holds a triangle with an angle near 180° whose cotangent weights grow without bound; a
// splitting whose two triangles face opposite ways (a non-convex cell) is never used. Such cells
// appear where the parametrization is sheared hard near chart corners, and with them the
// plain mean gave errors that grew as the texels shrank.
CellElement cell_element(const Vector3d& x00, const Vector3d& x10, const Vector3d& x01,
                         const Vector3d& x11) {
  CellElement a, b;
  // Split along 00–11: (00, 10, 11) and (00, 11, 01).
  add_triangle(a, {0, 1, 3}, {{{-1, 0}, {1, -1}, {0, 1}}}, x10 - x00, x11 - x10);
  add_triangle(a, {0, 3, 2}, {{{0, -1}, {1, 0}, {-1, 1}}}, x11 - x01, x01 - x00);
  // Split along 10–01: (00, 10, 01) and (10, 11, 01).
  add_triangle(b, {0, 1, 2}, {{{-1, -1}, {1, 0}, {0, 1}}}, x10 - x00, x01 - x00);
  add_triangle(b, {1, 3, 2}, {{{0, -1}, {1, 1}, {-1, 0}}}, x11 - x01, x11 - x10);
  const double ea = cot(x00 - x10, x11 - x10) + cot(x11 - x01, x00 - x01);
  const double eb = cot(x10 - x00, x01 - x00) + cot(x01 - x11, x10 - x11);
  double wa = 0.5 + 0.5 * std::clamp((ea - eb) / kTau, -1.0, 1.0);
  if (!std::isfinite(wa)) wa = 0.5;  // a collapsed triangle: decided below
  const bool a_folds = (x10 - x00).cross(x11 - x00).dot((x11 - x00).cross(x01 - x00)) <= 0.0;
  const bool b_folds = (x10 - x00).cross(x01 - x00).dot((x11 - x10).cross(x01 - x10)) <= 0.0;
  if (a_folds && !b_folds) wa = 0.0;
  if (b_folds && !a_folds) wa = 1.0;
  if (a.degenerate) wa = 0.0;
  if (b.degenerate) wa = a.degenerate ? 0.5 : 1.0;
  CellElement e;
  e.degenerate = (a.degenerate && b.degenerate) || (a_folds && b_folds);
  for (int p = 0; p < 4; ++p) {
    e.mass[p] = wa * a.mass[p] + (1 - wa) * b.mass[p];
    for (int q = 0; q < 4; ++q) e.k[p][q] = wa * a.k[p][q] + (1 - wa) * b.k[p][q];
  }
  return e;
}

}  // namespace detail

namespace {

// K's rows: per sample, the samples of the 3 × 3 texel windows around its copies (the corners
// of the cells at it), sorted; rows of samples one chart holds need no merging.
void row_structure(const TexelTopology& t, SurfaceOperators& ops) {
  const std::size_t n = t.num_samples();
  // The copies of the shared samples, by sample.
  std::vector<std::size_t> copy_start(n + 1, 0), copies;
  for (std::size_t l = 0; l < t.num_local(); ++l) ++copy_start[t.sample_of_local[l] + 1];
  for (std::size_t p = 0; p < n; ++p) copy_start[p + 1] += copy_start[p];
  copies.resize(t.num_local());
  {
    std::vector<std::size_t> next(copy_start.begin(), copy_start.end() - 1);
    for (std::size_t l = 0; l < t.num_local(); ++l) copies[next[t.sample_of_local[l]]++] = l;
  }
  const auto columns = [&](std::size_t p, std::vector<std::size_t>& out) {
    out.clear();
    for (std::size_t c = copy_start[p]; c < copy_start[p + 1]; ++c) {
      const auto [k, at] = t.chart_texel(copies[c]);
      const chart::ChartRectangle& r = t.rectangles[k];
      for (std::int64_t j = std::max<std::int64_t>(at[1] - 1, 0);
           j <= std::min(at[1] + 1, r.height); ++j)
        for (std::int64_t i = std::max<std::int64_t>(at[0] - 1, 0);
             i <= std::min(at[0] + 1, r.width); ++i)
          out.push_back(t.sample_of_local[t.local(k, i, j)]);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  // One pass: each chunk of samples keeps its rows' columns, then they are laid end to end.
  constexpr std::size_t kChunk = 4096;
  std::vector<std::vector<std::uint32_t>> chunk_columns((n + kChunk - 1) / kChunk);
  std::vector<std::uint32_t> size(n, 0);
  mesh::parallel_for(chunk_columns.size(), 1, [&](std::size_t c) {
    std::vector<std::size_t> cols;
    for (std::size_t p = c * kChunk; p < std::min(n, (c + 1) * kChunk); ++p) {
      columns(p, cols);
      size[p] = static_cast<std::uint32_t>(cols.size());
      for (std::size_t q : cols) chunk_columns[c].push_back(static_cast<std::uint32_t>(q));
    }
  });
  ops.row_start.assign(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p) ops.row_start[p + 1] = ops.row_start[p] + size[p];
  ops.column.resize(ops.row_start[n]);
  mesh::parallel_for(chunk_columns.size(), 1, [&](std::size_t c) {
    std::copy(chunk_columns[c].begin(), chunk_columns[c].end(),
              ops.column.begin() + static_cast<std::ptrdiff_t>(ops.row_start[c * kChunk]));
    std::vector<std::uint32_t>().swap(chunk_columns[c]);
  });
}

// The position of K_pq among row p's entries.
std::size_t entry(const SurfaceOperators& ops, std::size_t p, std::size_t q) {
  std::size_t e = ops.row_start[p];
  while (ops.column[e] != q) ++e;
  return e;
}

}  // namespace

SurfaceOperators surface_operators(const TexelTopology& t,
                                   const ChartField<Eigen::Vector3d>& positions) {
  const GridLayout& l = *positions.layout;
  if (l.num_charts() != t.num_charts())
    throw UsageError("surface operators: the positions are not on this topology's charts");
  if (t.num_samples() > std::numeric_limits<std::uint32_t>::max())
    throw UsageError(
        fmt::format("surface operators: {} samples, more than the 2^32 - 1 that K's "
                    "column indices hold",
                    t.num_samples()));
  SurfaceOperators ops;
  const std::size_t n = t.num_samples();
  row_structure(t, ops);
  ops.mass.assign(n, 0.0);
  ops.stiffness.assign(ops.column.size(), 0.0);
  // Charts in parallel; a sample only one chart holds is summed there, cell by cell. What goes
  // to a shared sample is kept and added afterwards chart by chart, so every entry is summed in
  // the same order (chart, then cell) on any thread count.
  struct Shared {
    std::size_t row = 0, entry = 0;  // entry kNoSample: the mass
    double value = 0.0;
  };
  std::vector<std::vector<Shared>> shared(t.num_charts());
  std::vector<std::size_t> degenerate(t.num_charts(), 0);
  mesh::parallel_for(t.num_charts(), 1, [&](std::size_t c) {
    const auto k = static_cast<Index>(c);
    const std::int64_t w = l.width[k], h = l.height[k];
    for (std::int64_t j = 0; j < h; ++j)
      for (std::int64_t i = 0; i < w; ++i) {
        const detail::CellElement e =
            detail::cell_element(positions.at(k, i, j), positions.at(k, i + 1, j),
                                 positions.at(k, i, j + 1), positions.at(k, i + 1, j + 1));
        if (e.degenerate) {
          ++degenerate[k];
          continue;
        }
        const std::array<std::size_t, 4> id{
            t.sample_of_local[t.local(k, i, j)], t.sample_of_local[t.local(k, i + 1, j)],
            t.sample_of_local[t.local(k, i, j + 1)], t.sample_of_local[t.local(k, i + 1, j + 1)]};
        for (int p = 0; p < 4; ++p) {
          const bool alone = t.copies[id[p]] == 1;
          if (alone)
            ops.mass[id[p]] += e.mass[p];
          else
            shared[k].push_back({id[p], kNoSample, e.mass[p]});
          for (int q = 0; q < 4; ++q) {
            const std::size_t at = entry(ops, id[p], id[q]);
            if (alone)
              ops.stiffness[at] += e.k[p][q];
            else
              shared[k].push_back({id[p], at, e.k[p][q]});
          }
        }
      }
  });
  for (std::size_t k = 0; k < t.num_charts(); ++k) {
    ops.degenerate_cells += degenerate[k];
    for (const Shared& x : shared[k]) {
      if (x.entry == kNoSample)
        ops.mass[x.row] += x.value;
      else
        ops.stiffness[x.entry] += x.value;
    }
  }
  for (std::size_t p = 0; p < n; ++p) {
    if (ops.mass[p] > 0.0) ops.max_rate = std::max(ops.max_rate, ops.row_bound(p) / ops.mass[p]);
    ops.area += ops.mass[p];
  }
  return ops;
}

double SurfaceOperators::row_bound(std::size_t p) const {
  double sum = 0.0;
  for (std::size_t e = row_start[p]; e < row_start[p + 1]; ++e) sum += std::abs(stiffness[e]);
  return sum;
}

std::vector<double> stable_mass(const SurfaceOperators& ops, double c, double margin) {
  std::vector<double> out = ops.mass;
  for (std::size_t p = 0; p < ops.num_samples(); ++p)
    out[p] = std::max(out[p], c * ops.row_bound(p) / (2.0 * margin));
  return out;
}

Eigen::SparseMatrix<double> SurfaceOperators::stiffness_matrix() const {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(column.size());
  for (std::size_t p = 0; p + 1 < row_start.size(); ++p)
    for (std::size_t e = row_start[p]; e < row_start[p + 1]; ++e)
      entries.emplace_back(static_cast<int>(p), static_cast<int>(column[e]), stiffness[e]);
  Eigen::SparseMatrix<double> k(static_cast<Eigen::Index>(num_samples()),
                                static_cast<Eigen::Index>(num_samples()));
  k.setFromTriplets(entries.begin(), entries.end());
  return k;
}

Eigen::VectorXd SurfaceOperators::laplacian(const Eigen::VectorXd& f) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(f.size());
  for (std::size_t p = 0; p < num_samples(); ++p) {
    if (!(mass[p] > 0.0)) continue;
    double s = 0.0;
    for (std::size_t e = row_start[p]; e < row_start[p + 1]; ++e)
      s += stiffness[e] * f[static_cast<Eigen::Index>(column[e])];
    out[static_cast<Eigen::Index>(p)] = -s / mass[p];
  }
  return out;
}

}  // namespace rectatlas::pde
