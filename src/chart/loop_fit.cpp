#include "chart/loop_fit.h"

#include <complex>
#include <limits>

namespace rectatlas::chart::detail {
namespace {

using C = std::complex<double>;

// The weighted means of both point sets, Σ w conj(f) t and the spreads Σ w |f|², Σ w |t|² of
// the centred points: in complex numbers the best similarity is t ≈ a (f − mean_from) + mean_to
// with a = cross / spread_from.
struct Moments {
  C mean_from = 0.0, mean_to = 0.0, cross = 0.0;
  double spread_from = 0.0, spread_to = 0.0;
  bool ok = false;  // both sets spread out
};

Moments moments(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                const std::vector<double>& weight) {
  Moments m;
  double total = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    m.mean_from += weight[i] * C(from[i].x(), from[i].y());
    m.mean_to += weight[i] * C(to[i].x(), to[i].y());
    total += weight[i];
  }
  if (!(total > 0.0)) return m;
  m.mean_from /= total;
  m.mean_to /= total;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const C f = C(from[i].x(), from[i].y()) - m.mean_from;
    const C t = C(to[i].x(), to[i].y()) - m.mean_to;
    m.cross += weight[i] * std::conj(f) * t;
    m.spread_from += weight[i] * std::norm(f);
    m.spread_to += weight[i] * std::norm(t);
  }
  m.ok = m.spread_from > 0.0 && m.spread_to > 0.0;
  return m;
}

}  // namespace

double similarity_residual(const std::vector<Eigen::Vector2d>& from,
                           const std::vector<Eigen::Vector2d>& to,
                           const std::vector<double>& weight) {
  const Moments m = moments(from, to, weight);
  if (!m.ok) return std::numeric_limits<double>::infinity();
  return (m.spread_to - std::norm(m.cross) / m.spread_from) / m.spread_to;
}

Eigen::Vector2d similarity_preimage(const std::vector<Eigen::Vector2d>& from,
                                    const std::vector<Eigen::Vector2d>& to,
                                    const std::vector<double>& weight, const Eigen::Vector2d& x) {
  const Moments m = moments(from, to, weight);
  if (!m.ok || std::abs(m.cross) == 0.0) return x;
  const C a = m.cross / m.spread_from;
  const C z = (C(x.x(), x.y()) - m.mean_to) / a + m.mean_from;
  return {z.real(), z.imag()};
}

}  // namespace rectatlas::chart::detail
