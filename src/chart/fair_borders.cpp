#include "chart/fair_borders.h"

#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/geometry2d.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "chart/clustering_editor.h"

namespace rectatlas::chart::detail {
namespace {

using Vec2 = Eigen::Vector2d;

// The 3D angle of face(out) at from_vertex(out).
double angle_at(const Mesh& mesh, Halfedge out) {
  return mesh::corner_angle(mesh.position(mesh.from_vertex(out)),
                            mesh.position(mesh.to_vertex(out)),
                            mesh.position(mesh.from_vertex(mesh.prev(out))));
}

// The two wedges at v, when exactly two charts meet there in one run of faces each and no edge
// at v is a seam or on the mesh boundary. `out` receives v's outgoing half-edges
// counter-clockwise, starting with the first of the run of the chart whose wedge spans the
// smaller 3D angle (x); that run has `k` faces, so out[0] and out[k] are the two border edges.
struct Wedge {
  std::vector<Halfedge> out;
  std::size_t k = 0;
  Index x = kInvalidIndex, y = kInvalidIndex;
  double angle_x = 0.0;
};

template <class ChartOf, class SeamOf>
bool find_wedge(const Mesh& mesh, Vertex v, ChartOf chart_of, SeamOf seam_of, Wedge& w) {
  w.out.clear();
  if (mesh.is_isolated(v) || mesh.is_boundary(v)) return false;
  bool seam = false;
  mesh.for_each_outgoing(v, [&](Halfedge h) {
    w.out.push_back(h);
    seam = seam || seam_of(mesh.edge(h));
  });
  if (seam) return false;
  const std::size_t n = w.out.size();
  std::size_t starts[2] = {0, 0};
  int changes = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (chart_of(mesh.face(w.out[i])) != chart_of(mesh.face(w.out[(i + n - 1) % n]))) {
      if (changes < 2) starts[changes] = i;
      ++changes;
    }
  if (changes != 2) return false;
  double angle[2] = {0.0, 0.0};
  for (int r = 0; r < 2; ++r)
    for (std::size_t i = starts[r]; i != starts[1 - r]; i = (i + 1) % n)
      angle[r] += angle_at(mesh, w.out[i]);
  const int r = angle[0] <= angle[1] ? 0 : 1;
  w.x = chart_of(mesh.face(w.out[starts[r]]));
  w.y = chart_of(mesh.face(w.out[starts[1 - r]]));
  w.k = (starts[1 - r] + n - starts[r]) % n;
  w.angle_x = angle[r];
  std::rotate(w.out.begin(), w.out.begin() + static_cast<std::ptrdiff_t>(starts[r]), w.out.end());
  return true;
}

// Radial edges are split between these fractions of their length from the cut vertex: where the
// chord would leave the wedge through an outer edge, or pass close to v, it bends there.
constexpr double kMinT = 0.1, kMaxT = 0.9;

// Distance from the apex of a wedge, developed into the plane, to where the chord from the point
// at distance p on its first ray to the point at distance q on its last ray (the rays `total`
// apart, total < π) crosses the ray at angle phi.
double chord_crossing(double p, double q, double total, double phi) {
  return p * q * std::sin(total) / (q * std::sin(total - phi) + p * std::sin(phi));
}

// Carries the flattening of a wedge at a vertex (at the origin) between the directions x0 and
// xk, counter-clockwise, to the wedge between y0 and yk of another flattening: angles from the
// first direction scale by the ratio of the two wedges' angles, and lengths by the ratio of the
// border edges' lengths, interpolated across. The border points x0 and xk go to y0 and yk, so
// the piece stays glued to its new chart; unlike an affine map, it stays tame when a wedge is
// nearly straight.
class PolarMap {
 public:
  PolarMap(const Vec2& x0, const Vec2& xk, const Vec2& y0, const Vec2& yk)
      : x0_(x0),
        y0_(y0),
        angle_x_(ccw_angle(x0, xk)),
        angle_y_(ccw_angle(y0, yk)),
        scale0_(y0.norm() / x0.norm()),
        scalek_(yk.norm() / xk.norm()) {}
  // A wedge below π on both sides, neither more than three times the other.
  bool valid() const {
    return angle_x_ > 0.0 && angle_x_ < std::numbers::pi && angle_y_ > 0.0 &&
           angle_y_ < std::numbers::pi && angle_y_ < 3.0 * angle_x_ && angle_x_ < 3.0 * angle_y_ &&
           std::isfinite(scale0_) && std::isfinite(scalek_);
  }
  Vec2 operator()(const Vec2& d) const {
    const double r = d.norm();
    if (r == 0.0) return Vec2::Zero();
    const double a = std::clamp(ccw_angle(x0_, d), 0.0, angle_x_) / angle_x_;
    const double turn = a * angle_y_;
    const Vec2 e = y0_.normalized();
    const Vec2 dir(e.x() * std::cos(turn) - e.y() * std::sin(turn),
                   e.x() * std::sin(turn) + e.y() * std::cos(turn));
    return ((1.0 - a) * scale0_ + a * scalek_) * r * dir;
  }

 private:
  // The counter-clockwise angle from a to b, in [0, 2π).
  static double ccw_angle(const Vec2& a, const Vec2& b) {
    const double t = std::atan2(mesh::cross2(a, b), a.dot(b));
    return t < 0.0 ? t + 2.0 * std::numbers::pi : t;
  }
  Vec2 x0_, y0_;
  double angle_x_, angle_y_, scale0_, scalek_;
};

}  // namespace

FairBordersResult fair_borders(Mesh& mesh, cluster::Clustering& c,
                               const FairBordersOptions& options) {
  FairBordersResult result;
  const double max_angle = std::numbers::pi - options.min_turn_degrees * std::numbers::pi / 180.0;
  const double max_dihedral = options.max_dihedral_degrees * std::numbers::pi / 180.0;

  // Decide on the input: which vertices to cut, and which chart's wedge.
  const auto chart_in = [&](Face f) { return c.face_cluster[f.idx()]; };
  const auto seam_in = [&](Edge e) { return c.edge_seam[e.idx()] != 0; };
  const auto uv_in = [&](Face f, Vertex w) -> const Vec2& {
    return c.corner_uv[f.idx()][mesh.corner_index(f, w)];
  };
  std::vector<std::uint8_t> cut(mesh.num_vertices(), 0);
  std::vector<std::pair<Vertex, Index>> cuts;  // the vertex and the chart whose wedge is cut
  std::vector<Edge> halved;
  Wedge w;
  for (Vertex v : mesh.vertices()) {
    if (!find_wedge(mesh, v, chart_in, seam_in, w) || w.angle_x >= max_angle) continue;
    const Halfedge first = w.out[0], last = w.out[w.k];
    if (std::abs(mesh::dihedral_angle(mesh, mesh.edge(first))) > max_dihedral ||
        std::abs(mesh::dihedral_angle(mesh, mesh.edge(last))) > max_dihedral)
      continue;
    // What the cut leaves of the wedge must reach inside the chart, through a radial vertex
    // that is not on its border: a piece with all three corners on the border is squashed
    // onto a rectangle side (a wedge of one face leaves only such pieces). Two cuts in one
    // wedge would split its radial edges twice.
    if (w.k < 2) continue;
    bool clash = false;
    for (std::size_t j = 1; j < w.k; ++j) {
      const Vertex a = mesh.to_vertex(w.out[j]);
      clash = clash || cut[a.idx()] || mesh.is_boundary(a);
      mesh.for_each_outgoing(a, [&](Halfedge h) {
        clash = clash || mesh.is_boundary(h) || chart_in(mesh.face(h)) != w.x;
      });
    }
    if (clash) continue;
    // The piece must fit, turned the right way, between the new chart's two border edges at v.
    const Vertex a0 = mesh.to_vertex(first), ak = mesh.to_vertex(last);
    const Face fx0 = mesh.face(first), fxk = mesh.face(w.out[w.k - 1]);
    const Face fy0 = mesh.face(mesh.opposite(first)), fyk = mesh.face(last);
    const PolarMap map(uv_in(fx0, a0) - uv_in(fx0, v), uv_in(fxk, ak) - uv_in(fxk, v),
                       uv_in(fy0, a0) - uv_in(fy0, v), uv_in(fyk, ak) - uv_in(fyk, v));
    if (!map.valid()) continue;
    cut[v.idx()] = 1;
    cuts.emplace_back(v, w.x);
    halved.push_back(mesh.edge(first));
    halved.push_back(mesh.edge(last));
  }
  if (cuts.empty()) {
    for (Face f : mesh.faces()) result.source.push_back(f);
    return result;
  }

  // The clustering follows the splits through a ClusteringEditor; which input face each face
  // lies in rides along as a face attribute, which Mesh::split_edge copies to the new faces.
  FaceAttribute<Index> source = mesh.add_face_attribute<Index>(kInvalidIndex);
  for (Face f : mesh.faces()) source[f] = f.idx();
  ClusteringEditor editor(mesh, c);

  // The chords run through the midpoints of the border edges at the cut vertices; an edge
  // between two cut vertices has one midpoint for both.
  std::sort(halved.begin(), halved.end());
  halved.erase(std::unique(halved.begin(), halved.end()), halved.end());
  for (Edge e : halved) editor.split_edge(e, 0.5);

  const auto chart_of = [&](Face f) { return editor.chart(f); };
  const auto seam_of = [&](Edge e) { return editor.seam(e); };
  const auto uv_of = [&](Face f, Vertex w) { return editor.corner_uv(f, mesh.corner_index(f, w)); };
  std::vector<std::pair<Edge, double>> splits;
  for (const auto& [v, x] : cuts) {
    if (!find_wedge(mesh, v, chart_of, seam_of, w) || w.x != x) continue;
    // Develop the wedge around v isometrically (its angle is below π) and split each radial
    // edge where the straight chord between the two midpoints crosses it.
    const Eigen::Vector3d& pv = mesh.position(v);
    const double p = (mesh.position(mesh.to_vertex(w.out[0])) - pv).norm();
    const double q = (mesh.position(mesh.to_vertex(w.out[w.k])) - pv).norm();
    std::vector<double> phi(w.k + 1, 0.0);
    for (std::size_t j = 0; j < w.k; ++j) phi[j + 1] = phi[j] + angle_at(mesh, w.out[j]);
    const double total = phi[w.k];
    splits.clear();
    for (std::size_t j = 1; j < w.k; ++j) {
      const Halfedge h = w.out[j];
      const double length = (mesh.position(mesh.to_vertex(h)) - pv).norm();
      const double t = std::clamp(chord_crossing(p, q, total, phi[j]) / length, kMinT, kMaxT);
      const Edge e = mesh.edge(h);
      splits.emplace_back(e, mesh.halfedge(e, 0) == h ? t : 1.0 - t);
    }
    for (const auto& [e, t] : splits) editor.split_edge(e, t);

    // The faces at v in x are now the piece cut off; carry their flattening into y's frame.
    if (!find_wedge(mesh, v, chart_of, seam_of, w) || w.x != x) continue;
    const Halfedge first = w.out[0], last = w.out[w.k];
    const Vertex m0 = mesh.to_vertex(first), mk = mesh.to_vertex(last);
    const Face fx0 = mesh.face(first), fxk = mesh.face(w.out[w.k - 1]);
    const Face fy0 = mesh.face(mesh.opposite(first)), fyk = mesh.face(last);
    const Vec2 xv = uv_of(fx0, v), yv = uv_of(fy0, v);
    const Vec2 y0 = uv_of(fy0, m0), yk = uv_of(fyk, mk);
    const PolarMap map(uv_of(fx0, m0) - xv, uv_of(fxk, mk) - xv, y0 - yv, yk - yv);
    for (std::size_t j = 0; j < w.k; ++j) {
      const Face f = mesh.face(w.out[j]);
      const auto vs = mesh.vertices(f);
      // The corners on the old border take the new chart's values exactly: they are glued.
      std::array<Vec2, 3> uv;
      for (int i = 0; i < 3; ++i)
        uv[i] = vs[i] == v    ? yv
                : vs[i] == m0 ? y0
                : vs[i] == mk ? yk
                              : yv + map(editor.corner_uv(f, i) - xv);
      editor.reassign(f, w.y, uv);
    }
    ++result.vertices_cut;
  }

  editor.commit();
  // The moved pieces change clusters, so the face lists and areas are made again, in face order.
  for (cluster::Cluster& k : c.clusters) {
    k.faces.clear();
    k.area = 0.0;
  }
  for (Face f : mesh.faces()) {
    cluster::Cluster& k = c.clusters[c.face_cluster[f.idx()]];
    k.faces.push_back(f);
    k.area += mesh::face_area(mesh, f);
    result.source.push_back(Face(source[f]));
  }
  return result;
}

}  // namespace rectatlas::chart::detail
