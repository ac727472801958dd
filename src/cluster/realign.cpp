#include "cluster/realign.h"

#include <rectatlas/mesh/geometry2d.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace rectatlas::cluster::detail {
namespace {

double box_area(const std::vector<Eigen::Vector2d>& points, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector2d q(c * p.x() + s * p.y(), -s * p.x() + c * p.y());
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).prod();
}

// Drops the points strictly inside the octagon of the extreme points in eight directions (Akl
// and Toussaint 1978): none of them is a hull vertex, and most of a cluster's points lie there.
void drop_interior(std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 16) return;
  const Eigen::Vector2d dirs[8] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                                   {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  Eigen::Vector2d extreme[8];
  for (int k = 0; k < 8; ++k) {
    extreme[k] = points.front();
    for (const auto& p : points)
      if (p.dot(dirs[k]) > extreme[k].dot(dirs[k])) extreme[k] = p;
  }
  const auto inside = [&](const Eigen::Vector2d& p) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d& a = extreme[k];
      const Eigen::Vector2d& b = extreme[(k + 1) % 8];
      if (a != b && !(mesh::orient2(a, b, p) > 0.0)) return false;
    }
    return true;
  };
  points.erase(std::remove_if(points.begin(), points.end(), inside), points.end());
}

// Angle of the minimum-area bounding rectangle: one of its sides lies along a convex hull edge
// (Freeman and Shapira 1975), so try each hull edge.
double min_box_angle(std::vector<Eigen::Vector2d> points) {
  drop_interior(points);
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && mesh::orient2(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && mesh::orient2(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  // Trying every hull edge costs O(h²); the hull of a ragged cluster has thousands of vertices,
  // so edges are grouped by direction (modulo 90°) into bins of 0.25° and each bin tried once.
  constexpr int kBins = 360;
  const double half_pi = 0.5 * std::numbers::pi;
  std::vector<double> bin_angle(kBins, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.squaredNorm() == 0.0) continue;
    const double angle = std::atan2(e.y(), e.x());
    const double folded = angle - half_pi * std::floor(angle / half_pi);
    const int bin = std::min(kBins - 1, static_cast<int>(folded / half_pi * kBins));
    if (std::isnan(bin_angle[bin])) bin_angle[bin] = angle;
  }
  double best_angle = 0.0, best = std::numeric_limits<double>::infinity();
  for (double angle : bin_angle) {
    if (std::isnan(angle)) continue;
    const double area = box_area(hull, angle);
    if (area < best) {
      best = area;
      best_angle = angle;
    }
  }
  return best_angle;
}

}  // namespace

std::vector<std::vector<Face>> members(const std::vector<Index>& face_cluster, std::size_t count) {
  std::vector<std::vector<Face>> out(count);
  for (std::size_t f = 0; f < face_cluster.size(); ++f)
    if (face_cluster[f] < count) out[face_cluster[f]].push_back(Face(static_cast<Index>(f)));
  return out;
}

void realign(const MeshCache& cache, const std::vector<Face>& faces, std::vector<Uv3>& uv,
             ClusterFrame& frame) {
  if (faces.empty()) return;
  double total = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (Face f : faces) {
    const double a = cache.area[f.idx()];
    const Uv3& u = uv[f.idx()];
    mean += a * (u[0] + u[1] + u[2]) / 3.0;
    total += a;
  }
  if (total > 0.0) mean /= total;

  // Eq. (2) in closed form: over a triangle with corners d_i (relative to the mean) the
  // integral of d dᵀ is A/12 (Σ d_i d_iᵀ + (Σ d_i)(Σ d_i)ᵀ).
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (Face f : faces) {
    const Uv3& u = uv[f.idx()];
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
    for (const auto& x : u) {
      const Eigen::Vector2d d = x - mean;
      s += d;
      m += d * d.transpose();
    }
    cov += cache.area[f.idx()] / 12.0 * (m + s * s.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  // Eigenvalues ascend: the major axis is the second eigenvector; make u the major axis.
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  double phi = std::atan2(major.y(), major.x());
  // A near-square cluster has an isotropic covariance whose eigenvectors say nothing about its
  // sides; the orientation of the smallest bounding rectangle does. Keep whichever of the two
  // frames gives the smaller rectangle (PCA on ties), so rectangles stay axis-aligned.
  std::vector<Eigen::Vector2d> points;
  points.reserve(3 * faces.size());
  for (Face f : faces)
    for (const auto& x : uv[f.idx()]) points.push_back(x - mean);
  const double pca_box = box_area(points, phi);
  const double hull_phi = min_box_angle(points);
  if (box_area(points, hull_phi) < 0.99 * pca_box) phi = hull_phi;
  // Keep the axis direction stable between iterations (an axis has two directions).
  phi = std::remainder(phi, std::numbers::pi);
  const double c = std::cos(phi), s = std::sin(phi);
  for (Face f : faces)
    for (auto& x : uv[f.idx()]) {
      const Eigen::Vector2d d = x - mean;
      x = Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    }
  frame.theta = std::remainder(frame.theta + phi, 2.0 * std::numbers::pi);
  // Side ratio of a uniform rectangle is sqrt(C_uu/C_vv) in its own frame; split it so that
  // a_u·a_v = 1 (§4.4).
  const Eigen::Vector2d u_axis(c, s), v_axis(-s, c);
  const double cuu = u_axis.dot(cov * u_axis), cvv = v_axis.dot(cov * v_axis);
  const double ratio = cvv > 0.0 && cuu > 0.0 ? std::sqrt(cuu / cvv) : 1.0;
  const double au = std::sqrt(std::clamp(ratio, 1e-3, 1e3));
  frame.aspect = Eigen::Vector2d(au, 1.0 / au);

  Face best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (Face f : faces) {
    const Uv3& u = uv[f.idx()];
    const auto side = [&](int i) {
      return mesh::cross2(u[i], u[(i + 1) % 3]);  // orientation of (u[i], u[i + 1], origin)
    };
    if (side(0) >= 0.0 && side(1) >= 0.0 && side(2) >= 0.0) {
      best = f;
      break;
    }
    const double d = ((u[0] + u[1] + u[2]) / 3.0).squaredNorm();
    if (d < best_distance) {
      best_distance = d;
      best = f;
    }
  }
  frame.centre_face = best;
}

}  // namespace rectatlas::cluster::detail
