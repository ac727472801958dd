#include "cluster/cross_field.h"

#include <rectatlas/mesh/geometry.h>

#include <Eigen/Geometry>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace rectatlas::cluster::detail {
namespace {

using Complex = std::complex<double>;

struct Basis {
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();
};

Basis face_basis(const std::array<Eigen::Vector3d, 3>& p) {
  const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
  Basis b;
  if (!(n.norm() > 0.0) || !((p[1] - p[0]).norm() > 0.0)) return b;
  b.e1 = (p[1] - p[0]).normalized();
  b.e2 = n.normalized().cross(b.e1);
  return b;
}

double angle_in(const Basis& b, const Eigen::Vector3d& v) {
  return std::atan2(v.dot(b.e2), v.dot(b.e1));
}

}  // namespace

CrossField cross_field(const MeshCache& cache, double smoothing_length) {
  const Mesh& mesh = cache.mesh;
  const std::size_t n = mesh.num_faces();
  CrossField out;
  out.direction.assign(n, Eigen::Vector3d::Zero());
  if (n == 0) return out;
  std::vector<Basis> basis(n);
  for (Face f : mesh.faces()) basis[f.idx()] = face_basis(cache.points(f));

  // Curvature per face as a traceless tensor, Σ β_e |e| (ê êᵀ − I/2), held as the complex
  // number Σ β_e |e| e^{2iα_e}; squared over its magnitude it is a 4-direction.
  std::vector<Complex> tensor(n, Complex(0.0, 0.0));
  std::vector<Eigen::Triplet<Complex>> triplets;
  triplets.reserve(2 * mesh.num_edges() + n);
  std::vector<double> diagonal(n, 0.0);
  for (Edge e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e, 0);
    const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    const Eigen::Vector3d v = mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h));
    // A mesh boundary pulls the field along it as a right-angled crease would (a flat sheet
    // has no curvature to follow).
    const double beta =
        (mesh.is_boundary(e) ? 0.5 * std::numbers::pi : mesh::dihedral_angle(mesh, e)) * v.norm();
    const double af = f.is_valid() ? angle_in(basis[f.idx()], v) : 0.0;
    const double ag = g.is_valid() ? angle_in(basis[g.idx()], v) : 0.0;
    if (f.is_valid()) tensor[f.idx()] += beta * std::polar(1.0, 2.0 * af);
    if (g.is_valid()) tensor[g.idx()] += beta * std::polar(1.0, 2.0 * ag);
    if (!f.is_valid() || !g.is_valid()) continue;
    const double area = cache.area[f.idx()] + cache.area[g.idx()];
    if (!(area > 0.0)) continue;
    const double w = v.squaredNorm() / area;
    const Complex r = std::polar(1.0, 4.0 * (ag - af));
    diagonal[f.idx()] += w;
    diagonal[g.idx()] += w;
    triplets.emplace_back(static_cast<int>(g.idx()), static_cast<int>(f.idx()), -w * r);
    triplets.emplace_back(static_cast<int>(f.idx()), static_cast<int>(g.idx()), -w * std::conj(r));
  }
  double mean_magnitude = 0.0;
  for (const Complex& c : tensor) mean_magnitude += std::abs(c);
  mean_magnitude /= static_cast<double>(n);
  const double mean_area = cache.total_area / static_cast<double>(n);
  const double t = smoothing_length > 0.0 && mean_area > 0.0
                       ? std::pow(cache.mean_edge / smoothing_length, 2.0) / mean_area
                       : 1.0;
  Eigen::VectorXcd rhs(static_cast<Eigen::Index>(n));
  for (std::size_t f = 0; f < n; ++f) {
    const double m = t * cache.area[f];
    diagonal[f] += m;
    const double a = std::abs(tensor[f]);
    rhs[static_cast<Eigen::Index>(f)] = a > 0.0 && mean_magnitude > 0.0
                                            ? m * tensor[f] * tensor[f] / (a * mean_magnitude)
                                            : Complex(0.0, 0.0);
    triplets.emplace_back(static_cast<int>(f), static_cast<int>(f),
                          Complex(diagonal[f] > 0.0 ? diagonal[f] : 1.0, 0.0));
  }
  Eigen::SparseMatrix<Complex> system(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  system.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<Complex>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-3);
  cg.setMaxIterations(200);
  cg.compute(system);
  const Eigen::VectorXcd z = cg.solve(rhs);
  for (std::size_t f = 0; f < n; ++f) {
    const double phi = 0.25 * std::arg(z[static_cast<Eigen::Index>(f)]);
    out.direction[f] = std::cos(phi) * basis[f].e1 + std::sin(phi) * basis[f].e2;
  }
  return out;
}

Eigen::Vector3d nearest_direction(const MeshCache& cache, const CrossField& field, Face f,
                                  const Eigen::Vector3d& towards) {
  const Eigen::Vector3d& d = field.direction[f.idx()];
  const Eigen::Vector3d q = mesh::face_normal(cache.mesh, f).cross(d);
  const double a = d.dot(towards), b = q.dot(towards);
  if (std::abs(a) >= std::abs(b)) return a >= 0.0 ? d : Eigen::Vector3d(-d);
  return b >= 0.0 ? q : Eigen::Vector3d(-q);
}

Walk walk_straight(const MeshCache& cache, Face f, const Eigen::Vector3d& p0,
                   const Eigen::Vector3d& d0, double length) {
  const Mesh& mesh = cache.mesh;
  Walk w;
  Eigen::Vector3d p = p0, d = d0.normalized();
  double left = length;
  int entered = -1;  // the edge of f the walk came in by
  Eigen::Vector3d nf = mesh::face_normal(mesh, f);
  for (std::size_t step = 0; step < 100000 && d.allFinite(); ++step) {
    const auto pts = cache.points(f);
    if (nf.isZero()) return w;
    const Eigen::Vector3d side = nf.cross(d);
    // The edge the ray p + x d leaves f by: the nearest crossing ahead, in f's plane.
    int exit = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (k == entered) continue;
      // Only an edge the ray leaves by: from a point on an edge (a walk may start on one), the
      // edge it lies on is crossed at distance 0, inwards.
      if (!(d.dot(nf.cross(pts[(k + 1) % 3] - pts[k])) < 0.0)) continue;
      const Eigen::Vector3d a = pts[k] - p, b = pts[(k + 1) % 3] - p;
      const double ya = a.dot(side), yb = b.dot(side);
      if ((ya > 0.0 && yb > 0.0) || (ya < 0.0 && yb < 0.0) || ya == yb) continue;
      const double s = ya / (ya - yb);
      const double x = a.dot(d) + s * (b.dot(d) - a.dot(d));
      if (x > -1e-12 && x < best) {
        best = x;
        exit = k;
      }
    }
    if (exit < 0) return w;
    best = std::max(best, 0.0);
    if (best >= left) {
      w.ok = true;
      w.face = f;
      w.point = p + left * d;
      w.direction = d;
      return w;
    }
    left -= best;
    p += best * d;
    const Halfedge h = mesh.halfedges(f)[exit];
    const Face g = mesh.face(mesh.opposite(h));
    if (!g.is_valid()) return w;
    // Unfold about the shared edge: the part along it stays, the part across it turns into
    // g's plane.
    const Eigen::Vector3d axis = (pts[(exit + 1) % 3] - pts[exit]).normalized();
    const Eigen::Vector3d ng = mesh::face_normal(mesh, g);
    if (ng.isZero()) return w;
    d = d.dot(axis) * axis + d.dot(nf.cross(axis)) * ng.cross(axis);
    d.normalize();
    entered = mesh.corner_index(g, mesh.to_vertex(h));  // g's edge from h's end to its start
    f = g;
    nf = ng;
  }
  return w;
}

double field_angle4(const CrossField& field, const std::array<Eigen::Vector3d, 3>& p, const Uv3& uv,
                    Face f) {
  // The direction as a combination of the face's two edges, carried to the same edges in UV.
  const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0];
  const Eigen::Vector3d& d = field.direction[f.idx()];
  const double aa = a.dot(a), ab = a.dot(b), bb = b.dot(b);
  const double det = aa * bb - ab * ab;
  if (!(det > 0.0)) return 0.0;
  const double s = (bb * a.dot(d) - ab * b.dot(d)) / det;
  const double r = (aa * b.dot(d) - ab * a.dot(d)) / det;
  const Eigen::Vector2d image = s * (uv[1] - uv[0]) + r * (uv[2] - uv[0]);
  return 4.0 * std::atan2(image.y(), image.x());
}

}  // namespace rectatlas::cluster::detail
