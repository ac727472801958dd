// The fluid's cells (include/rectatlas/pde/fluid.h): their geometry, and the transfers between
// the per-cell velocity d and the samples: the reconstructed velocity, the weak divergence B d
// and the pressure gradient D p.

#include <rectatlas/mesh/parallel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "pde/cell_element.h"
#include "pde/fluid_state.h"

namespace rectatlas::pde::fluid {
namespace {

using Eigen::Vector3d;

// Each shared sample's owner slot gets the sum over its copies, in the halo plan's order, and
// every copy the owner's total: the same sums on any thread count.
template <class T>
void add_copies(const FluidSolver::State& s, ChartField<T>& out) {
  const HaloPlan& plan = s.grids->halo;
  for (std::size_t n = 0; n < plan.sync_dst.size(); ++n)
    out.values[plan.sync_src[n]] += out.values[plan.sync_dst[n]];
  sync(plan, out);
}

// out(slot) = Σ of contribution(cell, corner) over the cells around each core slot in its chart
// (corner 0 … 3: the slot is the cell's 00, 10, 01 or 11), then, `across_charts`, over the copies
// of each shared sample (add_copies).
template <class T, class Fn>
void gather(const FluidSolver::State& s, ChartField<T>& out, Fn&& contribution,
            bool across_charts = true) {
  const GridLayout& l = *s.grids->layout;
  mesh::parallel_for(s.slot_rows.size(), 4, [&](std::size_t r) {
    const auto k = static_cast<Index>(s.slot_rows[r][0]);
    const std::int64_t j = s.slot_rows[r][1], w = l.width[k], h = l.height[k];
    T* row = out.values.data() + l.index(k, 0, j);
    for (std::int64_t i = 0; i <= w; ++i) {
      T sum = zero<T>();
      if (i > 0 && j > 0) sum += contribution(s.cell(k, i - 1, j - 1), 3);
      if (i < w && j > 0) sum += contribution(s.cell(k, i, j - 1), 2);
      if (i > 0 && j < h) sum += contribution(s.cell(k, i - 1, j), 1);
      if (i < w && j < h) sum += contribution(s.cell(k, i, j), 0);
      row[i] = sum;
    }
  });
  if (across_charts) add_copies(s, out);
}

// Q d for every cell, into s.cell_scratch.
void cell_products(const FluidSolver::State& s) {
  s.cell_scratch.resize(s.d.size());
  mesh::parallel_for(s.d.size(), 4096, [&](std::size_t c) {
    const auto& q = s.q[c];
    const Vector3d& d = s.d[c];
    s.cell_scratch[c] = {q[0] * d[0] + q[1] * d[1] + q[2] * d[2],
                         q[1] * d[0] + q[3] * d[1] + q[4] * d[2],
                         q[2] * d[0] + q[4] * d[1] + q[5] * d[2]};
  });
}

}  // namespace

void set_up_cells(FluidSolver::State& s) {
  const ChartGrids& g = *s.grids;
  const GridLayout& l = *g.layout;
  s.cell_first.assign(l.num_charts() + 1, 0);
  for (std::size_t k = 0; k < l.num_charts(); ++k)
    s.cell_first[k + 1] = s.cell_first[k] + static_cast<std::size_t>(l.width[k] * l.height[k]);
  const std::size_t cells = s.cell_first.back();
  s.info.resize(l.num_charts());
  for (std::size_t k = 0; k < l.num_charts(); ++k)
    s.info[k] = {static_cast<double>(l.width[k]),
                 static_cast<double>(l.height[k]),
                 l.width[k],
                 l.height[k],
                 l.index(static_cast<Index>(k), 0, 0),
                 l.stride[k],
                 s.cell_first[k]};
  s.q.assign(cells, {});
  s.area.assign(cells, 0.0);
  s.jacobian.assign(cells, {});
  s.normal.assign(cells, {});
  s.centre.assign(cells, Vector3d::Zero());
  s.d.assign(cells, Vector3d::Zero());
  for (std::size_t k = 0; k < l.num_charts(); ++k) {
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      s.slot_rows.push_back({static_cast<std::int64_t>(k), j});
    for (std::int64_t j = 0; j < l.height[k]; ++j)
      s.cell_rows.push_back({static_cast<std::int64_t>(k), j});
  }
  mesh::parallel_for(s.cell_rows.size(), 1, [&](std::size_t r) {
    const auto k = static_cast<Index>(s.cell_rows[r][0]);
    const std::int64_t j = s.cell_rows[r][1];
    for (std::int64_t i = 0; i < l.width[k]; ++i) {
      const std::size_t c = s.cell(k, i, j);
      const Vector3d& x00 = g.positions.at(k, i, j);
      const Vector3d& x10 = g.positions.at(k, i + 1, j);
      const Vector3d& x01 = g.positions.at(k, i, j + 1);
      const Vector3d& x11 = g.positions.at(k, i + 1, j + 1);
      s.centre[c] = 0.25 * (x00 + x10 + x01 + x11);
      const detail::CellElement e = detail::cell_element(x00, x10, x01, x11);
      if (e.degenerate) continue;
      s.q[c] = {e.k[1][1], e.k[1][2], e.k[1][3], e.k[2][2], e.k[2][3], e.k[3][3]};
      s.area[c] = e.mass[0] + e.mass[1] + e.mass[2] + e.mass[3];
      const Vector3d xu = 0.5 * ((x10 - x00) + (x11 - x01));
      const Vector3d xv = 0.5 * ((x01 - x00) + (x11 - x10));
      const Vector3d n = xu.cross(xv);
      if (!(n.norm() > 1e-12 * (xu.squaredNorm() + xv.squaredNorm()))) continue;
      const Vector3d unit = n.normalized();
      for (int a = 0; a < 3; ++a) {
        s.jacobian[c][a] = static_cast<float>(xu[a]);
        s.jacobian[c][3 + a] = static_cast<float>(xv[a]);
        s.normal[c][a] = static_cast<float>(unit[a]);
      }
    }
  });
  s.v = ChartField<Eigen::Vector2f>(g.layout);
  s.slot_scratch = ChartField<Vector6d>(g.layout);
  s.scalar_scratch = ChartField<double>(g.layout);
}

void reconstruct(const FluidSolver::State& s, ChartField<Vector3d>& out,
                 ChartField<Eigen::Vector2f>* texel) {
  cell_products(s);
  // Per cell (E^T Q d, A): its texel components times its area. Per slot their sums over its own
  // chart's cells give the trace velocity (one-sided on a chart's sides, so a trace follows each
  // chart's own frame up to its border; 3-D means across a crease would shorten the vector in
  // both frames); the 3-D velocity J E^T Q d / A summed over every chart's cells at a sample
  // gives u.
  gather(
      s, s.slot_scratch,
      [&](std::size_t c, int) {
        Vector6d v;
        v << area_velocity(s, c), area_texel_velocity(s, c), s.area[c];
        return v;
      },
      false);
  const GridLayout& l = *s.grids->layout;
  const auto rows = [&](auto&& fn) {
    mesh::parallel_for(s.slot_rows.size(), 4, [&](std::size_t r) {
      const auto k = static_cast<Index>(s.slot_rows[r][0]);
      const std::size_t first = l.index(k, 0, s.slot_rows[r][1]);
      for (std::size_t n = first; n <= first + static_cast<std::size_t>(l.width[k]); ++n) fn(n);
    });
  };
  if (texel != nullptr)
    rows([&](std::size_t n) {
      const Vector6d& v = s.slot_scratch.values[n];
      texel->values[n] = v[5] > 0.0 ? Eigen::Vector2f(static_cast<float>(v[3] / v[5]),
                                                      static_cast<float>(v[4] / v[5]))
                                    : Eigen::Vector2f::Zero();
    });
  add_copies(s, s.slot_scratch);
  rows([&](std::size_t n) {
    const Vector6d& v = s.slot_scratch.values[n];
    out.values[n] = v[5] > 0.0 ? Vector3d(v.head<3>() / v[5]) : Vector3d::Zero();
  });
}

void weak_divergence(const FluidSolver::State& s, std::vector<double>& out) {
  cell_products(s);
  gather(s, s.scalar_scratch, [&](std::size_t c, int corner) {
    const Vector3d& qd = s.cell_scratch[c];
    return corner == 0 ? -(qd[0] + qd[1] + qd[2]) : qd[corner - 1];
  });
  const HaloPlan& plan = s.grids->halo;
  out.resize(plan.owner_slot.size());
  mesh::parallel_for(out.size(), 4096,
                     [&](std::size_t p) { out[p] = s.scalar_scratch.values[plan.owner_slot[p]]; });
}

void subtract_gradient(FluidSolver::State& s, const std::vector<double>& p) {
  const GridLayout& l = *s.grids->layout;
  const std::vector<std::size_t>& id = s.grids->halo.sample_of_slot;
  mesh::parallel_for(s.cell_rows.size(), 1, [&](std::size_t r) {
    const auto k = static_cast<Index>(s.cell_rows[r][0]);
    const std::int64_t j = s.cell_rows[r][1];
    const std::size_t below = l.index(k, 0, j), above = l.index(k, 0, j + 1);
    for (std::int64_t i = 0; i < l.width[k]; ++i) {
      const auto n = static_cast<std::size_t>(i);
      const double p00 = p[id[below + n]], p10 = p[id[below + n + 1]];
      const double p01 = p[id[above + n]], p11 = p[id[above + n + 1]];
      s.d[s.cell(k, i, j)] -= Vector3d(p10 - p00, p01 - p00, p11 - p00);
    }
  });
}

double divergence_norm(const SurfaceOperators& ops, const std::vector<double>& b) {
  return std::sqrt(sum(b.size(), [&](std::size_t p) {
    return ops.mass[p] > 0.0 ? b[p] * b[p] / ops.mass[p] : 0.0;
  }));
}

}  // namespace rectatlas::pde::fluid
