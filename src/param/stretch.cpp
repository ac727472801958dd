#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/param/stretch.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace rectatlas::param {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

FaceStretch face_stretch(const std::array<Eigen::Vector3d, 3>& p,
                         const std::array<Eigen::Vector2d, 3>& uv) {
  FaceStretch r;
  r.surface_area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  const Eigen::Vector2d e1 = uv[1] - uv[0];
  const Eigen::Vector2d e2 = uv[2] - uv[0];
  const double area = 0.5 * mesh::cross2(e1, e2);
  r.uv_area = area;
  r.flipped = area < 0.0;
  if (!(area > 0.0)) {  // flipped, zero or NaN: the texture→surface map does not exist
    r.l2 = r.linf = kInf;
    r.gamma_min = 0.0;
    return r;
  }
  // Sander et al. 2001, eq. for the partial derivatives of the affine map S(s, t) = p.
  const double inv = 1.0 / (2.0 * area);
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  Eigen::Vector3d st = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& a = uv[static_cast<std::size_t>((i + 1) % 3)];
    const Eigen::Vector2d& b = uv[static_cast<std::size_t>((i + 2) % 3)];
    ss += p[static_cast<std::size_t>(i)] * (a.y() - b.y());
    st += p[static_cast<std::size_t>(i)] * (b.x() - a.x());
  }
  ss *= inv;
  st *= inv;
  const double a = ss.dot(ss);
  const double b = ss.dot(st);
  const double c = st.dot(st);
  if (!std::isfinite(a) || !std::isfinite(c)) {  // area underflowed relative to the positions
    r.l2 = r.linf = kInf;
    return r;
  }
  // Eigenvalues of the 2×2 metric tensor [[a, b], [b, c]]; the root is clamped because rounding
  // can make a + c − root slightly negative for a near-singular map.
  const double root = std::sqrt((a - c) * (a - c) + 4.0 * b * b);
  r.linf = std::sqrt(0.5 * (a + c + root));
  r.gamma_min = std::sqrt(std::max(0.0, 0.5 * (a + c - root)));
  r.l2 = std::sqrt(0.5 * (a + c));
  return r;
}

void StretchSums::add(const FaceStretch& fs) {
  if (fs.flipped) ++flipped_;
  area_uv_ += fs.uv_area;
  // A face covering no surface contributes nothing to Sander's area-weighted norm.
  if (!(fs.surface_area > 0.0)) return;
  area3_ += fs.surface_area;
  if (!std::isfinite(fs.l2)) {
    infinite_ = true;
    return;
  }
  l2sq_area_ += fs.l2 * fs.l2 * fs.surface_area;
  max_linf_ = std::max(max_linf_, fs.linf);
}

StretchSummary StretchSums::summary() const {
  StretchSummary s;
  s.flipped = flipped_;
  if (infinite_ || !(area3_ > 0.0) || !(area_uv_ > 0.0)) {
    s.l2 = s.max_linf = kInf;
    s.efficiency = 0.0;
    return s;
  }
  // Scaling UV by k = sqrt(ΣA3 / ΣA) makes the areas equal and divides each stretch by k.
  const double inv_k = std::sqrt(area_uv_ / area3_);
  s.l2 = std::sqrt(l2sq_area_ / area3_) * inv_k;
  s.max_linf = max_linf_ * inv_k;
  s.efficiency = 1.0 / (s.l2 * s.l2);
  return s;
}

StretchSummary stretch_summary(std::span<const std::array<Eigen::Vector3d, 3>> p,
                               std::span<const std::array<Eigen::Vector2d, 3>> uv) {
  if (p.size() != uv.size()) {
    throw UsageError("stretch_summary: " + std::to_string(p.size()) + " position triples but " +
                     std::to_string(uv.size()) + " UV triples");
  }
  StretchSums sums;
  for (std::size_t f = 0; f < p.size(); ++f) sums.add(face_stretch(p[f], uv[f]));
  return sums.summary();
}

}  // namespace rectatlas::param
