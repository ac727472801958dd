// Per-sample metric, gradient and divergence by central differences on the grids (one-sided
// where the halo holds no sample, e.g. beyond the mesh boundary).

#include <rectatlas/pde/operators.h>

#include <Eigen/Geometry>

#include <cmath>
#include <utility>

namespace rectatlas::pde {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

bool holds(double x) { return std::isfinite(x); }
bool holds(const Vector2d& x) { return std::isfinite(x.x()); }
bool holds(const Vector3d& x) { return std::isfinite(x.x()); }

// One axis's difference at slot s: central where both slots ±step hold a value (the halo holds
// NaN where no surface is), one-sided where one does.
template <class T>
T difference(const T* v, std::size_t s, std::ptrdiff_t step) {
  const auto a = static_cast<std::ptrdiff_t>(s);
  const bool lo = holds(v[a - step]), hi = holds(v[a + step]);
  if (lo && hi) return 0.5 * (v[a + step] - v[a - step]);
  if (hi) return v[a + step] - v[a];
  if (lo) return v[a] - v[a - step];
  return v[a] - v[a];
}

// The differences along i and j at a core slot of chart k.
template <class T>
std::pair<T, T> differences(const GridLayout& l, const T* v, Index k, std::size_t s) {
  return {difference(v, s, 1), difference(v, s, static_cast<std::ptrdiff_t>(l.stride[k]))};
}

}  // namespace

SampleMetric sample_metric(const ChartField<Vector3d>& positions) {
  const GridLayout& l = *positions.layout;
  SampleMetric m;
  m.layout = positions.layout;
  m.g.assign(l.size(), Eigen::Vector4d::Zero());
  const Vector3d* x = positions.values.data();
  for_each_core(l, [&](Index k, std::int64_t, std::int64_t, std::size_t s) {
    const auto [xu, xv] = differences(l, x, k, s);
    m.g[s] = {xu.squaredNorm(), xu.dot(xv), xv.squaredNorm(), xu.cross(xv).norm()};
  });
  return m;
}

ChartField<Vector2d> gradient(const SampleMetric& metric, const ChartField<double>& f) {
  const GridLayout& l = *metric.layout;
  ChartField<Vector2d> out(metric.layout, Vector2d::Zero());
  for_each_core(l, [&](Index k, std::int64_t, std::int64_t, std::size_t s) {
    const auto [fu, fv] = differences(l, f.values.data(), k, s);
    const Eigen::Vector4d& g = metric.g[s];
    const double det = g[0] * g[2] - g[1] * g[1];
    if (det > 0.0) out.values[s] = Vector2d(g[2] * fu - g[1] * fv, -g[1] * fu + g[0] * fv) / det;
  });
  return out;
}

ChartField<double> divergence(const SampleMetric& metric, const HaloPlan& plan,
                              const ChartField<Vector2d>& v) {
  const GridLayout& l = *metric.layout;
  ChartField<Vector2d> flux(metric.layout, Vector2d::Zero());
  for_each_core(l, [&](Index, std::int64_t, std::int64_t, std::size_t s) {
    flux.values[s] = metric.g[s][3] * v.values[s];
  });
  exchange(plan, flux, true, Vector2d(std::nan(""), std::nan("")));
  ChartField<double> out(metric.layout, 0.0);
  for_each_core(l, [&](Index k, std::int64_t, std::int64_t, std::size_t s) {
    const auto [du, dv] = differences(l, flux.values.data(), k, s);
    const double root = metric.g[s][3];
    out.values[s] = root > 0.0 ? (du.x() + dv.y()) / root : 0.0;
  });
  sync(plan, out);
  return out;
}

}  // namespace rectatlas::pde
