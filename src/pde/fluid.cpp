// Stable fluids on the chart grids (include/rectatlas/pde/fluid.h): set-up, the step's stages,
// forces and the measures of the state.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/random.h>
#include <rectatlas/mesh/stopwatch.h>

#include <Eigen/Geometry>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "pde/fluid_trace.h"

namespace rectatlas::pde {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

void check(const FluidOptions& o) {
  if (!(o.dt > 0.0) || !std::isfinite(o.dt))
    throw UsageError(fmt::format("fluid: dt must be positive and finite, not {}", o.dt));
  if (!(o.viscosity >= 0.0) || !std::isfinite(o.viscosity))
    throw UsageError(fmt::format("fluid: viscosity must be 0 or more, not {}", o.viscosity));
  if (o.dyes < 1 || o.dyes > kMaxDyes)
    throw UsageError(fmt::format("fluid: {} dyes; 1 to {} are possible", o.dyes, kMaxDyes));
  if (!(o.initial_speed >= 0.0) || !std::isfinite(o.initial_speed))
    throw UsageError(
        fmt::format("fluid: the initial speed must be 0 or more, not {}", o.initial_speed));
  for (std::size_t n = 0; n < o.jets.size(); ++n) {
    const Jet& j = o.jets[n];
    if (!(j.radius > 0.0) || !std::isfinite(j.radius))
      throw UsageError(
          fmt::format("fluid: jet {}: the radius must be positive, not {}", n, j.radius));
    if (!j.position.allFinite() || !j.direction.allFinite() || !std::isfinite(j.strength) ||
        !std::isfinite(j.dye_rate) || std::isnan(j.start) || std::isnan(j.end))
      throw UsageError(fmt::format("fluid: jet {}: a value is not finite", n));
    if (j.dye < -1 || j.dye >= o.dyes)
      throw UsageError(
          fmt::format("fluid: jet {}: dye {} does not exist ({} dyes)", n, j.dye, o.dyes));
  }
}

// The minimal rotation taking unit vector `from` to unit vector `to`, applied to v (Rodrigues);
// v unchanged where the normals are opposite or unknown.
Vector3d rotated(const Vector3d& v, const Vector3d& from, const Vector3d& to) {
  const double c = from.dot(to);
  if (!(c > -0.99)) return v;
  const Vector3d a = from.cross(to);
  return v * c + a.cross(v) + a * (a.dot(v) / (1.0 + c));
}

Vector3d as_vector(const std::array<float, 3>& n) { return {n[0], n[1], n[2]}; }

// Line integrals of a constant vector along cell (k, i, j)'s edges from its corner 00.
Vector3d edge_integrals(const ChartGrids& g, Index k, std::int64_t i, std::int64_t j,
                        const Vector3d& u) {
  const Vector3d& x00 = g.positions.at(k, i, j);
  return {(g.positions.at(k, i + 1, j) - x00).dot(u), (g.positions.at(k, i, j + 1) - x00).dot(u),
          (g.positions.at(k, i + 1, j + 1) - x00).dot(u)};
}

// Semi-Lagrangian advection does not conserve: the total ∫ c it loses or gains is put back where
// the step changed c, in proportion to the change (Σ M |Δc| weights), so that a region the flow
// left alone (a constant dye, say) stays exactly as it was.
void conserve(const ChartGrids& g, const ChartField<double>& before, ChartField<double>& after) {
  const SurfaceOperators& ops = g.operators;
  const std::vector<std::size_t>& owner = g.halo.owner_slot;
  const double lost = fluid::sum(owner.size(), [&](std::size_t p) {
    return ops.mass[p] * (before.values[owner[p]] - after.values[owner[p]]);
  });
  const double weight = fluid::sum(owner.size(), [&](std::size_t p) {
    return ops.mass[p] * std::abs(after.values[owner[p]] - before.values[owner[p]]);
  });
  if (!(weight > 0.0)) return;
  const double scale = lost / weight;
  mesh::parallel_for(owner.size(), 4096, [&](std::size_t p) {
    double& b = after.values[owner[p]];
    b += scale * std::abs(b - before.values[owner[p]]);
  });
}

// K p = B d, warm-started from the last pressure (in a run of steps, extrapolated from the last
// two), and d −= D p.
void project_pressure(FluidSolver::State& s, FluidStepStats& stats, bool extrapolate) {
  fluid::weak_divergence(s, s.rhs);
  stats.divergence_before = fluid::divergence_norm(s.grids->operators, s.rhs);
  if (extrapolate && s.steps >= 2) {
    mesh::parallel_for(s.pressure.size(), 4096, [&](std::size_t p) {
      const double now = s.pressure[p];
      s.pressure[p] = 2.0 * now - s.previous_pressure[p];
      s.previous_pressure[p] = now;
    });
  } else if (extrapolate) {
    s.previous_pressure = s.pressure;
  }
  stats.poisson = s.poisson->solve(s.rhs, s.pressure);
  fluid::subtract_gradient(s, s.pressure);
}

}  // namespace

FluidSolver::FluidSolver(const ChartGrids& grids, const FluidOptions& options)
    : s_(std::make_unique<State>()) {
  check(options);
  const mesh::Stopwatch watch;
  State& s = *s_;
  s.grids = &grids;
  s.options = options;
  fluid::set_up_cells(s);
  s.u = ChartField<Vector3d>(grids.layout);
  s.u_carried = ChartField<Vector3d>(grids.layout);
  for (int d = 0; d < options.dyes; ++d) {
    s.dye[d] = ChartField<double>(grids.layout);
    s.dye_next[d] = ChartField<double>(grids.layout);
  }
  const std::size_t n = grids.topology.num_samples();
  s.pressure.assign(n, 0.0);
  s.poisson = std::make_unique<PoissonSolver>(grids.topology, grids.operators, options.poisson);
  if (options.viscosity > 0.0) {
    PoissonOptions vo = options.poisson;
    vo.tolerance = options.viscosity_tolerance;
    vo.mass_weight = 1.0 / (options.viscosity * options.dt);
    s.viscous = std::make_unique<PoissonSolver>(grids.topology, grids.operators, vo);
  }
  // Each jet's cells and owner samples, once: the jets do not move.
  const HaloPlan& plan = grids.halo;
  s.jet_cells.resize(options.jets.size());
  s.jet_samples.resize(options.jets.size());
  const GridLayout& l = *grids.layout;
  for (std::size_t j = 0; j < options.jets.size(); ++j) {
    const Jet& jet = options.jets[j];
    const double r2 = jet.radius * jet.radius, sigma2 = 0.25 * r2;
    const Vector3d dir = jet.direction.norm() > 0.0 ? jet.direction.normalized() : Vector3d::Zero();
    for (std::size_t k = 0; k < l.num_charts(); ++k)
      for (std::int64_t y = 0; y < l.height[k]; ++y)
        for (std::int64_t x = 0; x < l.width[k]; ++x) {
          const auto kk = static_cast<Index>(k);
          const std::size_t c = s.cell(kk, x, y);
          const double e = (s.centre[c] - jet.position).squaredNorm();
          if (e < r2 && s.area[c] > 0.0)
            s.jet_cells[j].push_back(
                {c, std::exp(-0.5 * e / sigma2) * edge_integrals(grids, kk, x, y, dir)});
        }
    if (jet.dye < 0) continue;
    for (std::size_t p = 0; p < n; ++p) {
      const double e = (grids.positions.values[plan.owner_slot[p]] - jet.position).squaredNorm();
      if (e < r2) s.jet_samples[j].push_back({plan.owner_slot[p], std::exp(-0.5 * e / sigma2)});
    }
  }
  if (options.initial_speed > 0.0) {
    // A few random plane waves of 3-D vectors over the bounding box, made divergence-free by the
    // projection and scaled to the speed asked for.
    Vector3d lo = s.centre.empty() ? Vector3d::Zero() : s.centre[0], hi = lo;
    for (const Vector3d& x : s.centre) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const double size = std::max((hi - lo).norm(), 1e-300);
    struct Wave {
      Vector3d k, a;
      double phase = 0.0;
    };
    std::vector<Wave> waves(8);
    std::uint64_t at = 0;
    const auto next = [&] { return 2.0 * mesh::uniform(options.seed, at++) - 1.0; };
    for (Wave& w : waves) {
      const Vector3d dir = Vector3d(next(), next(), next()).normalized();
      w.k = dir * (2.0 * std::numbers::pi * (1.5 + 1.5 * (next() + 1.0)) / size);
      w.a = Vector3d(next(), next(), next());
      w.phase = std::numbers::pi * next();
    }
    set_velocity([&](const Vector3d& x, const Vector3d&) {
      Vector3d u = Vector3d::Zero();
      for (const Wave& w : waves) u += w.a * std::sin(w.k.dot(x) + w.phase);
      return u;
    });
    project();
    const double energy = kinetic_energy();
    const double area = grids.operators.area;
    if (energy > 0.0 && area > 0.0) {
      const double scale = options.initial_speed / std::sqrt(2.0 * energy / area);
      for (Vector3d& d : s.d) d *= scale;
    }
    s.pressure.assign(n, 0.0);
  }
  s.seconds.setup = watch.seconds();
}

FluidSolver::~FluidSolver() = default;
FluidSolver::FluidSolver(FluidSolver&&) noexcept = default;
FluidSolver& FluidSolver::operator=(FluidSolver&&) noexcept = default;

FluidStepStats FluidSolver::step() {
  State& s = *s_;
  ++s.changes;
  const ChartGrids& g = *s.grids;
  const GridLayout& l = *g.layout;
  const HaloPlan& plan = g.halo;
  const double dt = s.options.dt;
  FluidStepStats stats;
  mesh::Stopwatch lap;
  std::atomic<std::size_t> side{0}, corner{0}, vertex{0}, boundary{0}, traces{0};
  // body(k, j, counters) traces row j of chart k and returns its traces; rows in parallel, the
  // counters summed (integers: the same on any thread count).
  const auto trace_rows = [&](const std::vector<std::array<std::int64_t, 2>>& rows, auto&& body) {
    mesh::parallel_for_chunks(std::size_t{0}, rows.size(), 2, [&](std::size_t a, std::size_t b) {
      fluid::Counters c;
      std::size_t n = 0;
      for (std::size_t r = a; r < b; ++r) n += body(static_cast<Index>(rows[r][0]), rows[r][1], c);
      side += c.side;
      corner += c.corner;
      vertex += c.vertex;
      boundary += c.boundary;
      traces += n;
    });
  };

  fluid::reconstruct(s, s.u, &s.v);
  s.seconds.reconstruct += lap.lap();

  // Dye: each owner sample's back-trace, the dyes bilinear at its foot; the copies follow.
  trace_rows(s.slot_rows, [&](Index k, std::int64_t j, fluid::Counters& c) {
    std::size_t n = 0;
    for (std::int64_t i = 0; i <= l.width[k]; ++i) {
      const std::size_t slot = l.index(k, i, j);
      if (plan.owner_slot[plan.sample_of_slot[slot]] != slot) continue;
      const ChartPoint foot = fluid::back_trace(
          s, {k, Vector2d(static_cast<double>(i), static_cast<double>(j))}, dt, c);
      ++n;
      const fluid::Cell at = fluid::cell_of(s, foot);
      for (int d = 0; d < s.options.dyes; ++d)
        s.dye_next[d].values[slot] = fluid::bilinear_at(s.dye[d], at);
    }
    return n;
  });
  for (int d = 0; d < s.options.dyes; ++d) {
    if (s.options.conserve_dye) conserve(g, s.dye[d], s.dye_next[d]);
    std::swap(s.dye[d], s.dye_next[d]);
    sync(plan, s.dye[d]);
  }
  s.seconds.advect_dye += lap.lap();

  // Viscosity: backward Euler on each 3-D component, (M/(ν dt) + K) u' = M u/(ν dt).
  if (s.viscous) {
    const SurfaceOperators& ops = g.operators;
    const double alpha = 1.0 / (s.options.viscosity * dt);
    const std::size_t n = ops.num_samples();
    std::vector<double>&x = s.component, &rhs = s.component_rhs;
    x.resize(n);
    rhs.resize(n);
    s.u_carried = s.u;
    for (int a = 0; a < 3; ++a) {
      for (std::size_t p = 0; p < n; ++p) {
        x[p] = s.u.values[plan.owner_slot[p]][a];
        rhs[p] = alpha * ops.mass[p] * x[p];
      }
      stats.viscosity_iterations += s.viscous->solve(rhs, x).iterations;
      for (std::size_t p = 0; p < n; ++p) s.u_carried.values[plan.owner_slot[p]][a] = x[p];
    }
    sync(plan, s.u_carried);
  }
  s.seconds.viscosity += lap.lap();

  // Velocity: each cell's centre traced back, the carried velocity there turned into the cell's
  // tangent plane and integrated along its edges.
  const ChartField<Vector3d>& carried = s.viscous ? s.u_carried : s.u;
  const double keep = s.options.keep_detail;
  trace_rows(s.cell_rows, [&](Index k, std::int64_t j, fluid::Counters& c) {
    std::size_t n = 0;
    for (std::int64_t i = 0; i < l.width[k]; ++i) {
      const std::size_t cell = s.cell(k, i, j);
      if (!(s.area[cell] > 0.0)) {
        s.d[cell].setZero();
        continue;
      }
      const ChartPoint foot = fluid::back_trace(
          s, {k, Vector2d(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5)}, dt, c);
      ++n;
      const fluid::Cell at = fluid::cell_of(s, foot);
      Vector3d u = rotated(fluid::bilinear_at(carried, at), as_vector(s.normal[at.cell]),
                           as_vector(s.normal[cell]));
      if (keep > 0.0) {
        // The cell's own velocity less the one interpolated at its centre, the detail that the
        // bilinear lookup smooths away, carried along instead.
        const Vector3d own = fluid::area_velocity(s, cell) / s.area[cell];
        const std::size_t c00 = l.index(k, i, j), up = l.stride[k];
        // (u, not the viscous step's result: the difference would undo the viscosity.)
        const Vector3d centre = 0.25 * (s.u.values[c00] + s.u.values[c00 + 1] +
                                        s.u.values[c00 + up] + s.u.values[c00 + up + 1]);
        u += keep * (own - centre);
      }
      s.d[cell] = edge_integrals(g, k, i, j, u);
    }
    return n;
  });
  s.seconds.advect_velocity += lap.lap();

  // Forces and dye sources of the jets active now.
  for (std::size_t jn = 0; jn < s.options.jets.size(); ++jn) {
    const Jet& jet = s.options.jets[jn];
    if (!(s.time >= jet.start && s.time < jet.end)) continue;
    const auto& pushes = s.jet_cells[jn];
    mesh::parallel_for(pushes.size(), 1024, [&](std::size_t m) {
      s.d[pushes[m].cell] += (dt * jet.strength) * pushes[m].delta;
    });
    if (jet.dye >= 0) {
      ChartField<double>& dye = s.dye[jet.dye];
      for (const State::Touch& t : s.jet_samples[jn])
        dye.values[t.index] = std::min(1.0, dye.values[t.index] + dt * jet.dye_rate * t.weight);
      sync(plan, dye);
    }
  }
  s.seconds.forces += lap.lap();

  project_pressure(s, stats, true);
  s.seconds.projection += lap.lap();
  s.counts = {traces.load(), side.load(), corner.load(), vertex.load(), boundary.load()};
  s.time += dt;
  ++s.steps;
  return stats;
}

FluidStepStats FluidSolver::project() {
  State& s = *s_;
  ++s.changes;
  FluidStepStats stats;
  project_pressure(s, stats, false);
  fluid::weak_divergence(s, s.rhs);
  stats.divergence_after = fluid::divergence_norm(s.grids->operators, s.rhs);
  return stats;
}

void FluidSolver::set_velocity(
    const std::function<Vector3d(const Vector3d& x, const Vector3d& n)>& u) {
  State& s = *s_;
  ++s.changes;
  const GridLayout& l = *s.grids->layout;
  for (std::size_t k = 0; k < l.num_charts(); ++k)
    for (std::int64_t j = 0; j < l.height[k]; ++j)
      for (std::int64_t i = 0; i < l.width[k]; ++i) {
        const auto kk = static_cast<Index>(k);
        const std::size_t c = s.cell(kk, i, j);
        if (!(s.area[c] > 0.0)) continue;
        const Vector3d n = as_vector(s.normal[c]);
        const Vector3d v = u(s.centre[c], n);
        s.d[c] = edge_integrals(*s.grids, kk, i, j, v - n * n.dot(v));
      }
}

void FluidSolver::set_dye(int d, const std::function<double(const Vector3d& x)>& f) {
  State& s = *s_;
  if (d < 0 || d >= s.options.dyes)
    throw UsageError(fmt::format("fluid: dye {} does not exist ({} dyes)", d, s.options.dyes));
  const HaloPlan& plan = s.grids->halo;
  for (std::size_t slot : plan.owner_slot)
    s.dye[d].values[slot] = f(s.grids->positions.values[slot]);
  sync(plan, s.dye[d]);
}

double FluidSolver::time() const { return s_->time; }
int FluidSolver::steps() const { return s_->steps; }

double FluidSolver::kinetic_energy() const {
  const State& s = *s_;
  return 0.5 * fluid::sum(s.d.size(), [&](std::size_t c) {
           const auto& q = s.q[c];
           const Vector3d& d = s.d[c];
           return q[0] * d[0] * d[0] + q[3] * d[1] * d[1] + q[5] * d[2] * d[2] +
                  2.0 * (q[1] * d[0] * d[1] + q[2] * d[0] * d[2] + q[4] * d[1] * d[2]);
         });
}

double FluidSolver::total_dye(int d) const {
  const State& s = *s_;
  if (d < 0 || d >= s.options.dyes)
    throw UsageError(fmt::format("fluid: dye {} does not exist ({} dyes)", d, s.options.dyes));
  const SurfaceOperators& ops = s.grids->operators;
  const std::vector<std::size_t>& owner = s.grids->halo.owner_slot;
  return fluid::sum(ops.num_samples(),
                    [&](std::size_t p) { return ops.mass[p] * s.dye[d].values[owner[p]]; });
}

double FluidSolver::divergence() const {
  std::vector<double> b;
  fluid::weak_divergence(*s_, b);
  return fluid::divergence_norm(s_->grids->operators, b);
}

ChartField<Vector3d> FluidSolver::velocity() const {
  ChartField<Vector3d> out(s_->grids->layout);
  fluid::reconstruct(*s_, out);
  exchange(s_->grids->halo, out);
  return out;
}

const ChartField<double>& FluidSolver::dye(int d) const {
  if (d < 0 || d >= s_->options.dyes)
    throw UsageError(fmt::format("fluid: dye {} does not exist ({} dyes)", d, s_->options.dyes));
  return s_->dye[d];
}

ChartPoint FluidSolver::locate(Index k, const Vector2d& p, const Vector2d& move, int* turns) const {
  fluid::Counters c;
  int t = 0;
  ChartPoint out = fluid::locate(*s_, k, p, move, t, c);
  if (turns != nullptr) *turns = t;
  return out;
}

Vector3d FluidSolver::position(const ChartPoint& p) const {
  return fluid::bilinear(*s_, s_->grids->positions, p);
}

ChartPoint FluidSolver::back_trace(const ChartPoint& from, double dt) const {
  State& s = *s_;
  if (s.traced != s.changes) {
    fluid::reconstruct(s, s.u, &s.v);
    s.traced = s.changes;
  }
  fluid::Counters c;
  ChartPoint out = fluid::back_trace(s, from, dt, c);
  s.counts.traces += 1;
  s.counts.side_crossings += c.side;
  s.counts.corner_crossings += c.corner;
  s.counts.stopped_at_vertex += c.vertex;
  s.counts.stopped_at_boundary += c.boundary;
  return out;
}

const TraceCounts& FluidSolver::trace_counts() const { return s_->counts; }
const FluidSolver::Seconds& FluidSolver::seconds() const { return s_->seconds; }

}  // namespace rectatlas::pde
