#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/parallel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace rectatlas::mesh {
namespace {

// Where the plain formulas may have overflowed or underflowed: a length or an area outside
// (kTiny, kHuge) comes from squares beyond the normal doubles (about 1e±308, so lengths beyond
// about 1e±154), and is then measured again scaled. Inside, the plain result is the answer.
constexpr double kTiny = 1e-150;
constexpr double kHuge = 1e150;

bool plain_is_safe(double x) { return x > kTiny && x < kHuge; }

// v times 2^-e, exactly (a power of two): scaled formulas give the plain ones' bits wherever
// neither overflows nor underflows.
Eigen::Vector3d scaled(const Eigen::Vector3d& v, int e) {
  return {std::scalbn(v.x(), -e), std::scalbn(v.y(), -e), std::scalbn(v.z(), -e)};
}

// |v| with v scaled to a largest coordinate in [1, 2) when the plain norm's squares overflow or
// underflow (coordinates near 1e300 or 1e-300).
double safe_norm(const Eigen::Vector3d& v) {
  const double plain = v.norm();
  if (plain_is_safe(plain)) return plain;
  const double s = v.cwiseAbs().maxCoeff();
  if (!(s > 0.0) || !std::isfinite(s)) return plain;  // zero, or a difference that overflowed
  const int e = std::ilogb(s);
  return std::scalbn(scaled(v, e).norm(), e);
}

Eigen::Vector3d face_cross(const Mesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  const Eigen::Vector3d& p0 = mesh.position(v[0]);
  return (mesh.position(v[1]) - p0).cross(mesh.position(v[2]) - p0);
}

// face_cross() scaled by 2^-2e, its edges by 2^-e to about 1 first, so that it neither
// overflows nor underflows; false for a face whose edges are zero or not finite.
bool scaled_face_cross(const Mesh& mesh, Face f, Eigen::Vector3d& cross, int& e) {
  const auto v = mesh.vertices(f);
  const Eigen::Vector3d a = mesh.position(v[1]) - mesh.position(v[0]);
  const Eigen::Vector3d b = mesh.position(v[2]) - mesh.position(v[0]);
  const double s = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  e = std::ilogb(s);
  cross = scaled(a, e).cross(scaled(b, e));
  return true;
}

std::vector<double> barycentric_areas(const Mesh& mesh) {
  std::vector<double> area(mesh.num_vertices(), 0.0);
  for (Face f : mesh.faces()) {
    const double a = face_area(mesh, f) / 3.0;
    for (Vertex v : mesh.vertices(f)) area[v.idx()] += a;
  }
  return area;
}

}  // namespace

double face_area(const Mesh& mesh, Face f) {
  const double plain = 0.5 * face_cross(mesh, f).norm();
  if (plain_is_safe(plain)) return plain;
  // The cross product of edges near 1e150 overflows, of edges near 1e-150 underflows (an area
  // beyond the doubles stays inf or 0).
  Eigen::Vector3d cross;
  int e = 0;
  if (!scaled_face_cross(mesh, f, cross, e)) return plain;
  return std::scalbn(0.5 * cross.norm(), 2 * e);
}

Eigen::Vector3d face_normal(const Mesh& mesh, Face f) {
  Eigen::Vector3d n = face_cross(mesh, f);
  double len = n.norm();
  if (!plain_is_safe(len)) {
    int e = 0;
    if (!scaled_face_cross(mesh, f, n, e)) return Eigen::Vector3d::Zero();
    len = n.norm();
  }
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

double total_area(const Mesh& mesh) {
  double sum = 0.0;
  for (Face f : mesh.faces()) sum += face_area(mesh, f);
  return sum;
}

double edge_length(const Mesh& mesh, Edge e) {
  const Halfedge h = mesh.halfedge(e, 0);
  return safe_norm(mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h)));
}

double longest_edge(const Mesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  const Eigen::Vector3d &a = mesh.position(v[0]), &b = mesh.position(v[1]),
                        &c = mesh.position(v[2]);
  return std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
}

double mean_longest_edge(const Mesh& mesh) {
  if (mesh.num_faces() == 0) return 0.0;
  double sum = 0.0;
  for (Face f : mesh.faces()) sum += longest_edge(mesh, f);
  return sum / static_cast<double>(mesh.num_faces());
}

std::vector<Eigen::Vector3d> vertex_normals(const Mesh& mesh) {
  // The corner angles (an atan2 each, most of the cost) in parallel; the sums in face order, so
  // the normals do not depend on the threads.
  std::vector<std::array<double, 3>> angle(mesh.num_faces());
  parallel_for(static_cast<Index>(mesh.num_faces()), 4096, [&](Index fi) {
    const auto v = mesh.vertices(Face(fi));
    for (int k = 0; k < 3; ++k)
      angle[fi][static_cast<std::size_t>(k)] = corner_angle(
          mesh.position(v[k]), mesh.position(v[(k + 1) % 3]), mesh.position(v[(k + 2) % 3]));
  });
  std::vector<Eigen::Vector3d> normals(mesh.num_vertices(), Eigen::Vector3d::Zero());
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    // The cross product carries twice the area; weighting it by the corner angle too keeps the
    // normal stable under re-triangulation (Max 1999 discusses the alternatives).
    const Eigen::Vector3d n = face_cross(mesh, f);
    for (int k = 0; k < 3; ++k)
      normals[v[k].idx()] += angle[f.idx()][static_cast<std::size_t>(k)] * n;
  }
  for (Eigen::Vector3d& n : normals) {
    const double len = n.norm();
    if (len > 0.0) n /= len;
  }
  return normals;
}

double dihedral_angle(const Mesh& mesh, Edge e) {
  if (mesh.is_boundary(e)) return 0.0;
  const Halfedge h = mesh.halfedge(e, 0);
  const Eigen::Vector3d n0 = face_normal(mesh, mesh.face(h));
  const Eigen::Vector3d n1 = face_normal(mesh, mesh.face(mesh.opposite(h)));
  const Eigen::Vector3d axis =
      (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).normalized();
  // Positive when the far vertex of the second face lies below the first face's plane (convex).
  const double angle = std::atan2(n0.cross(n1).dot(axis), n0.dot(n1));
  return angle;
}

std::vector<double> gaussian_curvature(const Mesh& mesh) {
  std::vector<double> defect(mesh.num_vertices(), 0.0);
  for (Vertex v : mesh.vertices())
    defect[v.idx()] = mesh.is_boundary(v) ? std::numbers::pi : 2.0 * std::numbers::pi;
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    for (int k = 0; k < 3; ++k)
      defect[v[k].idx()] -= corner_angle(mesh.position(v[k]), mesh.position(v[(k + 1) % 3]),
                                         mesh.position(v[(k + 2) % 3]));
  }
  const std::vector<double> area = barycentric_areas(mesh);
  for (Vertex v : mesh.vertices())
    defect[v.idx()] =
        area[v.idx()] > 0.0 && !mesh.is_isolated(v) ? defect[v.idx()] / area[v.idx()] : 0.0;
  return defect;
}

std::vector<double> mean_curvature(const Mesh& mesh) {
  std::vector<double> h(mesh.num_vertices(), 0.0);
  for (Edge e : mesh.edges()) {
    const double w = std::abs(dihedral_angle(mesh, e)) * edge_length(mesh, e) / 4.0;
    const Halfedge he = mesh.halfedge(e, 0);
    h[mesh.to_vertex(he).idx()] += w;
    h[mesh.from_vertex(he).idx()] += w;
  }
  const std::vector<double> area = barycentric_areas(mesh);
  for (Vertex v : mesh.vertices())
    h[v.idx()] = area[v.idx()] > 0.0 ? h[v.idx()] / area[v.idx()] : 0.0;
  return h;
}

double BoundingBox::diagonal() const { return safe_norm(max - min); }

BoundingBox bounding_box(const Mesh& mesh) {
  BoundingBox box;
  bool any = false;
  for (Vertex v : mesh.vertices()) {
    if (mesh.is_isolated(v) && mesh.num_faces() > 0) continue;
    const Eigen::Vector3d& p = mesh.position(v);
    if (!any) {
      box.min = box.max = p;
      any = true;
    } else {
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  }
  return box;
}

EdgeLengthStats edge_length_stats(const Mesh& mesh) {
  EdgeLengthStats stats;
  if (mesh.num_edges() == 0) return stats;
  std::vector<double> lengths(mesh.num_edges());
  for (Edge e : mesh.edges()) lengths[e.idx()] = edge_length(mesh, e);
  double sum = 0.0;
  for (double l : lengths) sum += l;
  const auto n = static_cast<double>(lengths.size());
  stats.mean = sum / n;
  const auto [lo, hi] = std::minmax_element(lengths.begin(), lengths.end());
  stats.min = *lo;
  stats.max = *hi;
  if (std::isinf(sum) && std::isfinite(stats.max)) {
    // Finite lengths near 1e308 whose sum overflows: summed scaled down by 2^64 (exactly).
    sum = 0.0;
    for (double l : lengths) sum += std::scalbn(l, -64);
    stats.mean = std::scalbn(sum / n, 64);
  }
  const auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  stats.median = *mid;
  return stats;
}

}  // namespace rectatlas::mesh
