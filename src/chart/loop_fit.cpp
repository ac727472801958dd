#include "chart/loop_fit.h"

#include <complex>
#include <limits>

namespace rectatlas::chart::detail {

double similarity_residual(const std::vector<Eigen::Vector2d>& from,
                           const std::vector<Eigen::Vector2d>& to,
                           const std::vector<double>& weight) {
  using C = std::complex<double>;
  const std::size_t n = from.size();
  C mean_from = 0.0, mean_to = 0.0;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_from += weight[i] * C(from[i].x(), from[i].y());
    mean_to += weight[i] * C(to[i].x(), to[i].y());
    total += weight[i];
  }
  if (!(total > 0.0)) return std::numeric_limits<double>::infinity();
  mean_from /= total;
  mean_to /= total;
  // In complex numbers a similarity is z ↦ a z + b; the best a is Σ w conj(f) t / Σ w |f|².
  C cross = 0.0;
  double spread_from = 0.0, spread_to = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const C f = C(from[i].x(), from[i].y()) - mean_from;
    const C t = C(to[i].x(), to[i].y()) - mean_to;
    cross += weight[i] * std::conj(f) * t;
    spread_from += weight[i] * std::norm(f);
    spread_to += weight[i] * std::norm(t);
  }
  if (!(spread_from > 0.0) || !(spread_to > 0.0)) return std::numeric_limits<double>::infinity();
  return (spread_to - std::norm(cross) / spread_from) / spread_to;
}

Eigen::Vector2d similarity_preimage(const std::vector<Eigen::Vector2d>& from,
                                    const std::vector<Eigen::Vector2d>& to,
                                    const std::vector<double>& weight, const Eigen::Vector2d& x) {
  using C = std::complex<double>;
  const std::size_t n = from.size();
  C mean_from = 0.0, mean_to = 0.0;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_from += weight[i] * C(from[i].x(), from[i].y());
    mean_to += weight[i] * C(to[i].x(), to[i].y());
    total += weight[i];
  }
  if (!(total > 0.0)) return x;
  mean_from /= total;
  mean_to /= total;
  C cross = 0.0;
  double spread_from = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const C f = C(from[i].x(), from[i].y()) - mean_from;
    cross += weight[i] * std::conj(f) * (C(to[i].x(), to[i].y()) - mean_to);
    spread_from += weight[i] * std::norm(f);
  }
  if (!(spread_from > 0.0) || std::abs(cross) == 0.0) return x;
  const C a = cross / spread_from;
  const C z = (C(x.x(), x.y()) - mean_to) / a + mean_from;
  return {z.real(), z.imag()};
}

}  // namespace rectatlas::chart::detail
