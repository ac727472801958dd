#pragma once
// Back-traces across chart borders (include/rectatlas/pde/fluid.h has the rules; docs/pde.md,
// "Fluids"), inline: the advection loops call them once or more per sample and cell.

#include <algorithm>
#include <cmath>

#include "pde/fluid_state.h"
#include "pde/lattice.h"

namespace rectatlas::pde::fluid {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Far enough that a point one rounding off a side is not sent back and forth across it.
inline constexpr double kInside = 1e-9;
// Chart-to-chart hops of one trace at most (a long trace over thin charts), then it stops.
inline constexpr int kMaxHops = 32;

inline const SideRun* run_at(const FluidSolver::State& s, Index k, int side, double along) {
  for (const SideRun& sr : s.grids->topology.runs[k]) {
    const chart::BorderRun& r = sr.run;
    if (side_index(r.side) == side && along >= static_cast<double>(r.begin) - kInside &&
        along <= static_cast<double>(r.begin + r.texels) + kInside)
      return &sr;
  }
  return nullptr;
}

inline ChartPoint locate_across(const FluidSolver::State& s, Index k, Vector2d p, Vector2d move,
                                int& turns, Counters& c) {
  const GridLayout& l = *s.grids->layout;
  // The segment from a (in chart k) to b, unfolded chart by chart: where it leaves a chart it
  // goes on in the neighbour across the run there, so a trace past a chart corner goes round it
  // through whichever sides the segment meets, extraordinary vertices included.
  Vector2d a = p, b = p + move;
  turns = 0;
  for (int hop = 0;; ++hop) {
    const auto w = static_cast<double>(l.width[k]), h = static_cast<double>(l.height[k]);
    const auto clamped = [&](const Vector2d& x) {
      return Vector2d(std::clamp(x[0], 0.0, w), std::clamp(x[1], 0.0, h));
    };
    if (b[0] >= -kInside && b[0] <= w + kInside && b[1] >= -kInside && b[1] <= h + kInside)
      return {k, clamped(b)};
    // A velocity that is not finite goes nowhere.
    if (!b.allFinite()) return {k, clamped(a)};
    if (hop == kMaxHops) {
      ++c.vertex;
      return {k, clamped(a)};
    }
    const Vector2d d = b - a;
    double t = 1.0;
    int side = -1;
    const auto exit = [&](double from, double to, double bound, int which) {
      const double at = (bound - from) / (to - from);
      if (at < t || side < 0) {
        t = at;
        side = which;
      }
    };
    if (b[0] < 0.0 && d[0] < 0.0) exit(a[0], b[0], 0.0, 3);
    if (b[0] > w && d[0] > 0.0) exit(a[0], b[0], w, 1);
    if (b[1] < 0.0 && d[1] < 0.0) exit(a[1], b[1], 0.0, 0);
    if (b[1] > h && d[1] > 0.0) exit(a[1], b[1], h, 2);
    if (side < 0) return {k, clamped(b)};
    const Vector2d e = clamped(a + std::clamp(t, 0.0, 1.0) * d);
    const double along = side % 2 == 0 ? e[0] : e[1];
    const double length = side % 2 == 0 ? w : h;
    const SideRun* sr = run_at(s, k, side, along);
    if (sr == nullptr || sr->run.neighbour == kInvalidIndex) {
      ++c.boundary;
      return {k, e};
    }
    ++(along < kInside || along > length - kInside ? c.corner : c.side);
    const FrameChange& f = sr->to_neighbour;
    const Vector2d offset(static_cast<double>(f.offset[0]), static_cast<double>(f.offset[1]));
    a = rotate(e, f.turns) + offset;
    b = rotate(b, f.turns) + offset;
    turns = (turns + f.turns) & 3;
    k = sr->run.neighbour;
  }
}

// The common case, a point that stays in its chart, without the loop.
inline ChartPoint locate(const FluidSolver::State& s, Index k, const Vector2d& p,
                         const Vector2d& move, int& turns, Counters& c) {
  const Vector2d b = p + move;
  const FluidSolver::State::ChartInfo& c0 = s.info[k];
  if (b[0] >= 0.0 && b[1] >= 0.0 && b[0] <= c0.w && b[1] <= c0.h) {
    turns = 0;
    return {k, b};
  }
  return locate_across(s, k, p, move, turns, c);
}

// The texel cell that holds a chart point: its index, the slot of its corner 00, the chart's row
// stride and the bilinear weights' fractions.
struct Cell {
  std::size_t cell = 0, slot = 0, stride = 0;
  double fx = 0.0, fy = 0.0;
};

inline Cell cell_of(const FluidSolver::State& s, const ChartPoint& p) {
  const FluidSolver::State::ChartInfo& c = s.info[p.chart];
  const std::int64_t i = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.at[0]), 0, c.wi - 1);
  const std::int64_t j = std::clamp<std::int64_t>(static_cast<std::int64_t>(p.at[1]), 0, c.hi - 1);
  return {c.cells + static_cast<std::size_t>(j * c.wi + i),
          c.core + static_cast<std::size_t>(j) * c.stride + static_cast<std::size_t>(i), c.stride,
          p.at[0] - static_cast<double>(i), p.at[1] - static_cast<double>(j)};
}

inline std::size_t cell_at(const FluidSolver::State& s, const ChartPoint& p) {
  return cell_of(s, p).cell;
}

template <class T>
T bilinear_at(const ChartField<T>& f, const Cell& c) {
  using S = scalar_t<T>;
  const auto fx = static_cast<S>(c.fx), fy = static_cast<S>(c.fy);
  const T* v = f.values.data() + c.slot;
  const T below = (S(1) - fx) * v[0] + fx * v[1];
  const T above = (S(1) - fx) * v[c.stride] + fx * v[c.stride + 1];
  return (S(1) - fy) * below + fy * above;
}

inline Vector3d bilinear(const FluidSolver::State& s, const ChartField<Vector3d>& f,
                         const ChartPoint& p) {
  return bilinear_at(f, cell_of(s, p));
}

inline double bilinear(const FluidSolver::State& s, const ChartField<double>& f,
                       const ChartPoint& p) {
  return bilinear_at(f, cell_of(s, p));
}

inline Vector2d texel_velocity(const FluidSolver::State& s, const ChartPoint& p) {
  return bilinear_at(s.v, cell_of(s, p)).cast<double>();
}

// Substeps of at most this many texels, so that each midpoint step sees a nearly linear field.
inline constexpr double kSubstep = 3.0;
inline constexpr int kMaxSubsteps = 8;

inline ChartPoint back_trace(const FluidSolver::State& s, const ChartPoint& from, double dt,
                             Counters& c) {
  // The midpoint rule per substep: x − h·v(x − ½h·v(x)), the midpoint's velocity turned back
  // into the substep's starting chart's frame.
  const Vector2d v0 = texel_velocity(s, from);
  // (Compared before the cast: a huge or NaN speed must not overflow it.)
  const double want = dt * v0.norm() / kSubstep;
  const int n = want > kMaxSubsteps - 1 ? kMaxSubsteps
                : want > 0.0            ? static_cast<int>(std::ceil(want))
                                        : 1;
  const double h = dt / n;
  Counters ignored;
  ChartPoint at = from;
  Vector2d v1 = v0;
  for (int m = 0; m < n; ++m) {
    if (m > 0) v1 = texel_velocity(s, at);
    int turns = 0;
    const ChartPoint mid = locate(s, at.chart, at.at, -0.5 * h * v1, turns, ignored);
    const Vector2d v2 = rotate(texel_velocity(s, mid), 4 - turns);
    at = locate(s, at.chart, at.at, -h * v2, turns, c);
  }
  return at;
}

}  // namespace rectatlas::pde::fluid
