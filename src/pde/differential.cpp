// Per-sample metric, gradient and divergence by central differences on the grids (one-sided
// where the halo holds no sample, e.g. beyond the mesh boundary).

#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/operators.h>

#include <Eigen/Geometry>

#include <cmath>

namespace rectatlas::pde {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

bool usable(const Vector3d& x) { return std::isfinite(x.x()); }

// The derivative along one axis at slot s, from the slots at −step and +step.
template <class T>
T central(const T* v, std::size_t s, std::ptrdiff_t step, bool lo_ok, bool hi_ok) {
  const auto a = static_cast<std::ptrdiff_t>(s);
  if (lo_ok && hi_ok) return 0.5 * (v[a + step] - v[a - step]);
  if (hi_ok) return v[a + step] - v[a];
  if (lo_ok) return v[a] - v[a - step];
  return v[a] - v[a];
}

}  // namespace

SampleMetric sample_metric(const ChartField<Vector3d>& positions) {
  const GridLayout& l = *positions.layout;
  SampleMetric m;
  m.layout = positions.layout;
  m.g.assign(l.size(), Eigen::Vector4d::Zero());
  const Vector3d* x = positions.values.data();
  mesh::parallel_for(l.num_charts(), 1, [&](std::size_t c) {
    const auto k = static_cast<Index>(c);
    const auto stride = static_cast<std::ptrdiff_t>(l.stride[k]);
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      for (std::int64_t i = 0; i <= l.width[k]; ++i) {
        const std::size_t s = l.index(k, i, j);
        const Vector3d xu = central(x, s, 1, usable(x[s - 1]), usable(x[s + 1]));
        const Vector3d xv =
            central(x, s, stride, usable(x[s - l.stride[k]]), usable(x[s + l.stride[k]]));
        m.g[s] = {xu.squaredNorm(), xu.dot(xv), xv.squaredNorm(), xu.cross(xv).norm()};
      }
  });
  return m;
}

ChartField<Vector2d> gradient(const SampleMetric& metric, const ChartField<double>& f) {
  const GridLayout& l = *metric.layout;
  ChartField<Vector2d> out(metric.layout, Vector2d::Zero());
  const double* v = f.values.data();
  mesh::parallel_for(l.num_charts(), 1, [&](std::size_t c) {
    const auto k = static_cast<Index>(c);
    const auto stride = static_cast<std::ptrdiff_t>(l.stride[k]);
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      for (std::int64_t i = 0; i <= l.width[k]; ++i) {
        const std::size_t s = l.index(k, i, j);
        const double fu = central(v, s, 1, std::isfinite(v[s - 1]), std::isfinite(v[s + 1]));
        const double fv = central(v, s, stride, std::isfinite(v[s - l.stride[k]]),
                                  std::isfinite(v[s + l.stride[k]]));
        const Eigen::Vector4d& g = metric.g[s];
        const double det = g[0] * g[2] - g[1] * g[1];
        if (!(det > 0.0)) continue;
        out.values[s] = Vector2d(g[2] * fu - g[1] * fv, -g[1] * fu + g[0] * fv) / det;
      }
  });
  return out;
}

ChartField<double> divergence(const SampleMetric& metric, const HaloPlan& plan,
                              const ChartField<Vector2d>& v) {
  const GridLayout& l = *metric.layout;
  ChartField<Vector2d> flux(metric.layout, Vector2d::Zero());
  for (std::size_t s = 0; s < l.size(); ++s)
    if (plan.sample_of_slot[s] != kNoSample) flux.values[s] = metric.g[s][3] * v.values[s];
  exchange(plan, flux, true, Vector2d(std::nan(""), std::nan("")));
  ChartField<double> out(metric.layout, 0.0);
  const Vector2d* q = flux.values.data();
  mesh::parallel_for(l.num_charts(), 1, [&](std::size_t c) {
    const auto k = static_cast<Index>(c);
    const auto stride = static_cast<std::ptrdiff_t>(l.stride[k]);
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      for (std::int64_t i = 0; i <= l.width[k]; ++i) {
        const std::size_t s = l.index(k, i, j);
        const Vector2d du =
            central(q, s, 1, std::isfinite(q[s - 1].x()), std::isfinite(q[s + 1].x()));
        const Vector2d dv = central(q, s, stride, std::isfinite(q[s - l.stride[k]].x()),
                                    std::isfinite(q[s + l.stride[k]].x()));
        const double root = metric.g[s][3];
        out.values[s] = root > 0.0 ? (du.x() + dv.y()) / root : 0.0;
      }
  });
  sync(plan, out);
  return out;
}

}  // namespace rectatlas::pde
