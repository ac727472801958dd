// Bilateral smoothing of the geometry image (include/rectatlas/pde/smoothing.h).

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/smoothing.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "smoothing_kernel.h"

namespace rectatlas::pde {
namespace {

using detail::ConstXyz;
using detail::Xyz;

// Beyond the mesh boundary the positions' halo holds this: every weight of such a texel
// underflows to exactly 0 (exp_neg's cut at 80), so the window needs no mask.
constexpr float kFar = 1.0e18F;

struct Field3 {
  ChartField<float> x, y, z;
  Field3(const std::shared_ptr<const GridLayout>& l, float fill)
      : x(l, fill), y(l, fill), z(l, fill) {}
  Xyz ptr() { return {x.values.data(), y.values.data(), z.values.data()}; }
  ConstXyz cptr() const { return {x.values.data(), y.values.data(), z.values.data()}; }
};

void sync3(const HaloPlan& plan, Field3& f) {
  sync(plan, f.x);
  sync(plan, f.y);
  sync(plan, f.z);
}

void exchange3(const HaloPlan& plan, Field3& f, float fixed) {
  exchange(plan, f.x, false, fixed);
  exchange(plan, f.y, false, fixed);
  exchange(plan, f.z, false, fixed);
}

struct Row {
  std::size_t first = 0, count = 0;  // core slots (i = 0 … w) of one chart row
  std::ptrdiff_t stride = 0;
};

// An interior extraordinary sample: its owner slot, the owner slots of the paper's n-gon (the
// n side and n diagonal neighbours) and its n cells, corners counter-clockwise from the lowest.
struct Star {
  std::size_t centre = 0;
  std::vector<std::size_t> ring;
  std::vector<std::array<std::size_t, 4>> cells;
};

struct Setup {
  std::optional<HaloPlan> own_plan;  // a Dirichlet plan when the grids' halo mirrors
  const HaloPlan* plan = nullptr;
  std::vector<Row> rows;
  std::vector<float> movable;          // per slot: 1 where the sample moves
  std::vector<std::uint8_t> valid;     // per slot: a surface sample is there (core or halo)
  std::vector<std::uint8_t> is_owner;  // per slot: the owner copy of its sample
  std::vector<Star> stars;
  std::vector<std::uint8_t> is_centre;  // per slot: the owner slot of an interior star
  // Core slots with a side neighbour beyond the mesh boundary, and their rows' strides.
  std::vector<std::size_t> edge_slots, edge_stride;
  std::vector<std::array<int, 2>> window;  // (di, dj)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};

std::vector<Star> interior_stars(const ChartGrids& g) {
  const TexelTopology& t = g.topology;
  const GridLayout& l = *g.layout;
  std::vector<Star> stars;
  for (const CornerStar& cs : t.stars) {
    if (!cs.extraordinary || cs.boundary || t.on_boundary[cs.sample] != 0) continue;
    Star s;
    s.centre = g.halo.owner_slot[cs.sample];
    std::vector<std::size_t> seen;
    for (const StarEntry& e : cs.charts) {
      const auto [ai, aj] = e.at;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if ((di == 0 && dj == 0) || !l.in_core(e.chart, ai + di, aj + dj)) continue;
          const std::size_t id = t.sample_of_local[t.local(e.chart, ai + di, aj + dj)];
          if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
          seen.push_back(id);
          s.ring.push_back(g.halo.owner_slot[id]);
        }
      for (int dj = -1; dj <= 0; ++dj)
        for (int di = -1; di <= 0; ++di) {
          const std::int64_t ci = ai + di, cj = aj + dj;
          if (!l.in_core(e.chart, ci, cj) || !l.in_core(e.chart, ci + 1, cj + 1)) continue;
          s.cells.push_back({l.index(e.chart, ci, cj), l.index(e.chart, ci + 1, cj),
                             l.index(e.chart, ci + 1, cj + 1), l.index(e.chart, ci, cj + 1)});
        }
    }
    stars.push_back(std::move(s));
  }
  return stars;
}

Setup make_setup(const ChartGrids& g, int radius) {
  Setup su;
  if (g.halo.options.boundary == Boundary::kDirichlet) {
    su.plan = &g.halo;
  } else {
    su.own_plan = halo_plan(g.topology, g.layout, {Boundary::kDirichlet});
    su.plan = &*su.own_plan;
  }
  const GridLayout& l = *g.layout;
  for (std::size_t k = 0; k < l.num_charts(); ++k)
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      su.rows.push_back({l.index(static_cast<Index>(k), 0, j),
                         static_cast<std::size_t>(l.width[k] + 1),
                         static_cast<std::ptrdiff_t>(l.stride[k])});
  su.movable.assign(l.size(), 0.0F);
  su.is_owner.assign(l.size(), 0);
  su.valid.assign(l.size(), 0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t s = 0; s < l.size(); ++s) {
    su.valid[s] = std::isfinite(g.positions.values[s].x()) ? 1 : 0;
    const std::size_t id = g.halo.sample_of_slot[s];
    if (id == kNoSample) continue;
    su.movable[s] = g.topology.on_boundary[id] != 0 ? 0.0F : 1.0F;
    su.is_owner[s] = g.halo.owner_slot[id] == s ? 1 : 0;
    lo = lo.cwiseMin(g.positions.values[s]);
    hi = hi.cwiseMax(g.positions.values[s]);
  }
  if (lo.allFinite() && hi.allFinite()) su.centre = 0.5 * (lo + hi);
  su.stars = interior_stars(g);
  su.is_centre.assign(l.size(), 0);
  for (const Star& star : su.stars) su.is_centre[star.centre] = 1;
  for (const Row& row : su.rows)
    for (std::size_t s = row.first; s < row.first + row.count; ++s) {
      const auto st = static_cast<std::size_t>(row.stride);
      if (su.valid[s + 1] && su.valid[s - 1] && su.valid[s + st] && su.valid[s - st]) continue;
      su.edge_slots.push_back(s);
      su.edge_stride.push_back(st);
    }
  for (int dj = -radius; dj <= radius; ++dj)
    for (int di = -radius; di <= radius; ++di) su.window.push_back({di, dj});
  return su;
}

Eigen::Vector3f at(ConstXyz f, std::size_t s) { return {f.x[s], f.y[s], f.z[s]}; }
void put(Xyz f, std::size_t s, const Eigen::Vector3f& v) {
  f.x[s] = v.x();
  f.y[s] = v.y();
  f.z[s] = v.z();
}
Eigen::Vector3f unit(const Eigen::Vector3f& v) {
  const float n = v.norm();
  return n > 0.0F ? Eigen::Vector3f(v / n) : Eigen::Vector3f::Zero();
}

// Step 1: central differences across the halo, vectorized along the rows; then the samples
// next to the mesh boundary again, one-sided where a neighbour is beyond it.
void grid_normals(const Setup& su, ConstXyz p, Xyz n) {
  mesh::parallel_for(su.rows.size(), std::size_t{8}, [&](std::size_t r) {
    const Row& row = su.rows[r];
    detail::central_normals(p, row.first, row.count, row.stride, n);
  });
  mesh::parallel_for(su.edge_slots.size(), std::size_t{256}, [&](std::size_t k) {
    const std::size_t s = su.edge_slots[k], st = su.edge_stride[k];
    const std::size_t e = su.valid[s + 1] ? s + 1 : s, w = su.valid[s - 1] ? s - 1 : s;
    const std::size_t nn = su.valid[s + st] ? s + st : s, ss = su.valid[s - st] ? s - st : s;
    put(n, s, unit((at(p, e) - at(p, w)).cross(at(p, nn) - at(p, ss))));
  });
  for (const Star& star : su.stars) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& c : star.cells)
      sum += (at(p, c[2]) - at(p, c[0])).cross(at(p, c[3]) - at(p, c[1]));
    put(n, star.centre, unit(sum));
  }
}

struct Widths {
  float ac = 0, as = 0, an = 0;  // 1 / 2σ² of the spatial, range and normal weights
};

// Step 2: one pass of the bilateral normal filter, n → m.
void filter_normals(const Setup& su, const Widths& wd, ConstXyz p, ConstXyz n, Xyz m) {
  mesh::parallel_for_chunks(std::size_t{0}, su.rows.size(), 8, [&](std::size_t b, std::size_t e) {
    std::vector<float> ax, ay, az;
    for (std::size_t r = b; r < e; ++r) {
      const Row& row = su.rows[r];
      ax.assign(row.count, 0.0F);
      ay.assign(row.count, 0.0F);
      az.assign(row.count, 0.0F);
      for (const auto& [di, dj] : su.window)
        detail::normal_pass(p, n, row.first, row.count, dj * row.stride + di, wd.ac, wd.an,
                            ax.data(), ay.data(), az.data());
      for (std::size_t i = 0; i < row.count; ++i)
        put(m, row.first + i, unit(Eigen::Vector3f(ax[i], ay[i], az[i])));
    }
  });
  for (const Star& star : su.stars) {
    const Eigen::Vector3f pc = at(p, star.centre), nc = at(n, star.centre);
    Eigen::Vector3f sum = nc;
    for (std::size_t q : star.ring) {
      const Eigen::Vector3f nq = at(n, q);
      sum +=
          detail::exp_neg((at(p, q) - pc).squaredNorm() * wd.ac + (nq - nc).squaredNorm() * wd.an) *
          nq;
    }
    put(m, star.centre, unit(sum));
  }
}

// Step 3: every movable sample moved along its normal, p → q: by the bilateral mean of its
// neighbours' heights over its tangent plane (Fleishman et al.), or over their chords' mid-normals.
// Returns the mean and largest step |d| of a surface sample (per row, then the rows in order).
SmoothingResult::Iteration move_samples(const Setup& su, const Widths& wd, bool planes, ConstXyz p,
                                        ConstXyz n, Xyz q) {
  std::vector<double> sum(su.rows.size(), 0.0), most(su.rows.size(), 0.0);
  std::vector<std::size_t> count(su.rows.size(), 0);
  mesh::parallel_for_chunks(std::size_t{0}, su.rows.size(), 8, [&](std::size_t b, std::size_t e) {
    std::vector<float> sw, swh;
    for (std::size_t r = b; r < e; ++r) {
      const Row& row = su.rows[r];
      sw.assign(row.count, 0.0F);
      swh.assign(row.count, 0.0F);
      for (const auto& [di, dj] : su.window) {
        const std::ptrdiff_t off = dj * row.stride + di;
        if (planes)
          detail::plane_pass(p, n, row.first, row.count, off, wd.ac, wd.as, wd.an, sw.data(),
                             swh.data());
        else
          detail::position_pass(p, n, row.first, row.count, off, wd.ac, wd.as, sw.data(),
                                swh.data());
      }
      const std::size_t s = row.first;
      for (std::size_t i = 0; i < row.count; ++i) {
        const float d = su.movable[s + i] * swh[i] / sw[i];
        q.x[s + i] = p.x[s + i] + d * n.x[s + i];
        q.y[s + i] = p.y[s + i] + d * n.y[s + i];
        q.z[s + i] = p.z[s + i] + d * n.z[s + i];
      }
      for (std::size_t i = 0; i < row.count; ++i)
        if (su.is_owner[s + i] != 0 && su.is_centre[s + i] == 0) {
          const double d = std::abs(static_cast<double>(su.movable[s + i] * swh[i] / sw[i]));
          sum[r] += d;
          most[r] = std::max(most[r], d);
          ++count[r];
        }
    }
  });
  double total = 0.0, top = 0.0;
  std::size_t samples = 0;
  for (const Star& star : su.stars) {
    const Eigen::Vector3f pc = at(p, star.centre), nc = at(n, star.centre);
    float sw = 1.0F, swh = 0.0F;
    for (std::size_t r : star.ring) {
      const Eigen::Vector3f d = at(p, r) - pc, nr = at(n, r);
      if (planes) {
        const float h = 0.5F * (nr + nc).dot(d);
        const float w = detail::exp_neg(d.squaredNorm() * wd.ac + h * h * wd.as +
                                        (nr - nc).squaredNorm() * wd.an);
        sw += w;
        swh += w * h;
      } else {
        const float h = nc.dot(d);
        const float w = detail::exp_neg(d.squaredNorm() * wd.ac + h * h * wd.as);
        sw += w;
        swh += w * h;
      }
    }
    const float d = su.movable[star.centre] * (swh / sw);
    put(q, star.centre, pc + d * nc);
    total += std::abs(d);
    top = std::max(top, static_cast<double>(std::abs(d)));
    ++samples;
  }
  for (std::size_t r = 0; r < su.rows.size(); ++r) {
    total += sum[r];
    top = std::max(top, most[r]);
    samples += count[r];
  }
  return {samples > 0 ? total / static_cast<double>(samples) : 0.0, top};
}

// The mean and largest |a − b| over the owner slots; per row, then the rows in order.
template <class Get>
std::pair<double, double> moves(const Setup& su, Get&& dist) {
  std::vector<double> sum(su.rows.size(), 0.0), most(su.rows.size(), 0.0);
  std::vector<std::size_t> count(su.rows.size(), 0);
  mesh::parallel_for(su.rows.size(), std::size_t{16}, [&](std::size_t r) {
    const Row& row = su.rows[r];
    for (std::size_t s = row.first; s < row.first + row.count; ++s) {
      if (su.is_owner[s] == 0) continue;
      const double d = dist(s);
      sum[r] += d;
      most[r] = std::max(most[r], d);
      ++count[r];
    }
  });
  double total = 0.0, top = 0.0;
  std::size_t n = 0;
  for (std::size_t r = 0; r < su.rows.size(); ++r) {
    total += sum[r];
    top = std::max(top, most[r]);
    n += count[r];
  }
  return {n > 0 ? total / static_cast<double>(n) : 0.0, top};
}

void check(const ChartGrids& g, const SmoothingOptions& o) {
  if (o.iterations < 0 || o.normal_iterations < 0)
    throw UsageError(fmt::format("smooth: iterations {} and normal iterations {} must be >= 0",
                                 o.iterations, o.normal_iterations));
  if (o.kernel_radius < 1 || o.kernel_radius > g.layout->halo)
    throw UsageError(
        fmt::format("smooth: the kernel radius is {}, outside 1 … {} (the chart grids' halo rings)",
                    o.kernel_radius, g.layout->halo));
  for (const auto& [v, name] : {std::pair{o.sigma_spatial, "sigma_spatial"},
                                {o.sigma_range, "sigma_range"},
                                {o.sigma_normal, "sigma_normal"}})
    if (!std::isfinite(v) || v < 0.0)
      throw UsageError(fmt::format("smooth: {} is {}, not a finite number >= 0", name, v));
}

}  // namespace

SmoothingResult smooth_positions(const ChartGrids& grids, const SmoothingOptions& o) {
  check(grids, o);
  const mesh::Stopwatch start;
  SmoothingResult r;
  const std::size_t samples = grids.topology.num_samples();
  r.spacing = samples > 0 && grids.operators.area > 0.0
                  ? std::sqrt(grids.operators.area / static_cast<double>(samples))
                  : 0.0;
  r.sigma_spatial = o.sigma_spatial > 0.0 ? o.sigma_spatial : 0.5 * o.kernel_radius * r.spacing;
  r.sigma_range = o.sigma_range > 0.0 ? o.sigma_range : r.spacing;
  r.sigma_normal = o.sigma_normal > 0.0 ? o.sigma_normal : 0.2;
  const int iterations = o.iterations > 0 ? o.iterations : 10;
  const auto inv2 = [](double s) { return s > 0.0 ? static_cast<float>(0.5 / (s * s)) : 0.0F; };
  const Widths wd{inv2(r.sigma_spatial), inv2(r.sigma_range), inv2(r.sigma_normal)};

  const Setup su = make_setup(grids, o.kernel_radius);
  const HaloPlan& plan = *su.plan;
  Field3 p(grids.layout, kFar), q(grids.layout, kFar);
  Field3 n(grids.layout, 0.0F), m(grids.layout, 0.0F);
  const auto start_at = [&](std::size_t s) -> Eigen::Vector3f {
    return (grids.positions.values[s] - su.centre).cast<float>();
  };
  for (const Row& row : su.rows)
    for (std::size_t s = row.first; s < row.first + row.count; ++s) put(p.ptr(), s, start_at(s));
  exchange3(plan, p, kFar);
  r.seconds_setup = start.seconds();

  const mesh::Stopwatch steps;
  for (int it = 0; it < iterations; ++it) {
    grid_normals(su, p.cptr(), n.ptr());
    sync3(plan, n);
    exchange3(plan, n, 0.0F);
    for (int pass = 0; pass < o.normal_iterations; ++pass) {
      filter_normals(su, wd, p.cptr(), n.cptr(), m.ptr());
      sync3(plan, m);
      exchange3(plan, m, 0.0F);
      std::swap(n, m);
    }
    r.per_iteration.push_back(
        move_samples(su, wd, o.method == SmoothingMethod::kMidNormal, p.cptr(), n.cptr(), q.ptr()));
    sync3(plan, q);
    exchange3(plan, q, kFar);
    std::swap(p, q);
    ++r.iterations;
    if (o.progress && !o.progress(r.iterations, iterations)) {
      r.stopped = r.iterations < iterations;
      break;
    }
  }
  r.seconds_iterations = steps.seconds();

  // The result is the input plus the float displacement, so that a sample that did not move
  // keeps its position bit for bit.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.positions = ChartField<Eigen::Vector3d>(grids.layout, Eigen::Vector3d(nan, nan, nan));
  const ConstXyz fin = p.cptr();
  for (const Row& row : su.rows)
    for (std::size_t s = row.first; s < row.first + row.count; ++s)
      r.positions.values[s] =
          grids.positions.values[s] + (at(fin, s).cast<double>() - start_at(s).cast<double>());
  sync(plan, r.positions);
  exchange(plan, r.positions, false, Eigen::Vector3d(nan, nan, nan));
  const auto [mean, most] = moves(su, [&](std::size_t s) {
    return (r.positions.values[s] - grids.positions.values[s]).norm();
  });
  r.mean_move = mean;
  r.max_move = most;
  return r;
}

}  // namespace rectatlas::pde
