#include "cluster/growth.h"

#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/geometry2d.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <rectatlas/mesh/union_find.h>

namespace rectatlas::cluster::detail {
namespace {

bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  const double d1 = mesh::orient2(a, b, c), d2 = mesh::orient2(a, b, d);
  const double d3 = mesh::orient2(c, d, a), d4 = mesh::orient2(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

Eigen::Vector2d centroid(const Uv3& u) { return (u[0] + u[1] + u[2]) / 3.0; }

}  // namespace

Eigen::Vector2d unfold(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                       const Eigen::Vector3d& pc) {
  const Eigen::Vector3d e = pb - pa;
  const double len = e.norm();
  const Eigen::Vector2d e2 = b - a;
  const double len2 = e2.norm();
  if (len <= 0.0 || len2 <= 0.0) return a;
  const double x = (pc - pa).dot(e) / len;
  const double y = (pc - pa).cross(e).norm() / len;
  const Eigen::Vector2d t = e2 / len2;
  const Eigen::Vector2d n(-t.y(), t.x());
  return a + x * t + y * n;
}

MeshCache::MeshCache(const Mesh& m, double feature_angle_degrees, double min_crease_length)
    : mesh(m) {
  centroid.resize(m.num_faces());
  area.resize(m.num_faces());
  edge_scale.resize(m.num_faces());
  for (Face f : m.faces()) {
    const auto p = points(f);
    centroid[f.idx()] = (p[0] + p[1] + p[2]) / 3.0;
    area[f.idx()] = mesh::face_area(m, f);
    edge_scale[f.idx()] =
        ((p[1] - p[0]).norm() + (p[2] - p[1]).norm() + (p[0] - p[2]).norm()) / 3.0;
    total_area += area[f.idx()];
  }
  for (Vertex v : m.vertices())
    if (m.valence(v) >= kPoleValence) poles.push_back(v);
  feature.assign(m.num_edges(), 0);
  const double limit = feature_angle_degrees * std::numbers::pi / 180.0;
  double length = 0.0;
  for (Edge e : m.edges()) {
    length += mesh::edge_length(m, e);
    if (std::abs(mesh::dihedral_angle(m, e)) > limit) feature[e.idx()] = 1;
  }
  mean_edge = m.num_edges() > 0 ? length / static_cast<double>(m.num_edges()) : 1.0;
  // Scans have many isolated sharp edges (dragon's scales: 1936 over 80°). Growth does not cross
  // them, so a cluster wraps around each and carries it as a seam, a slit in its chart; only
  // crease lines at least min_crease_length long are features.
  if (min_crease_length > 0.0) {
    rectatlas::detail::UnionFind lines(m.num_vertices());
    for (Edge e : m.edges())
      if (feature[e.idx()] != 0)
        lines.unite(m.from_vertex(m.halfedge(e, 0)).idx(), m.to_vertex(m.halfedge(e, 0)).idx());
    std::vector<double> line_length(m.num_vertices(), 0.0);
    const auto line = [&](Edge e) { return lines.find(m.from_vertex(m.halfedge(e, 0)).idx()); };
    for (Edge e : m.edges())
      if (feature[e.idx()] != 0) line_length[line(e)] += mesh::edge_length(m, e);
    for (Edge e : m.edges())
      if (feature[e.idx()] != 0 && line_length[line(e)] < min_crease_length) feature[e.idx()] = 0;
  }
}

std::array<Eigen::Vector3d, 3> MeshCache::points(Face f) const {
  const auto v = mesh.vertices(f);
  return {mesh.position(v[0]), mesh.position(v[1]), mesh.position(v[2])};
}

bool touches(const Mesh& mesh, const std::vector<Index>& face_cluster, Index c, Face f, Vertex v) {
  bool found = false;
  mesh.for_each_outgoing(v, [&](Halfedge h) {
    const Face g = mesh.face(h);
    if (g.is_valid() && g != f && face_cluster[g.idx()] == c) found = true;
  });
  return found;
}

Uv3 flatten_alone(const std::array<Eigen::Vector3d, 3>& p) {
  Uv3 u;
  u[0] = Eigen::Vector2d::Zero();
  u[1] = Eigen::Vector2d((p[1] - p[0]).norm(), 0.0);
  u[2] = unfold(u[0], u[1], p[0], p[1], p[2]);
  const Eigen::Vector2d c = centroid(u);
  for (auto& x : u) x -= c;
  return u;
}

Growth::Growth(const MeshCache& cache, const GrowthOptions& options)
    : cache_(cache),
      mesh_(cache.mesh),
      options_(options),
      distance_scale_(4.0 * std::sqrt(cache.total_area) + std::numeric_limits<double>::min()),
      grid_(2.0 * cache.mean_edge) {
  reset();
}

void Growth::reset() {
  face_cluster.assign(mesh_.num_faces(), kInvalidIndex);
  uv.assign(mesh_.num_faces(), Uv3{});
  seam.assign(mesh_.num_edges(), 0);
  by_criteria.assign(mesh_.num_faces(), 0);
  added_at_.assign(mesh_.num_faces(), 0);
  steps_.assign(mesh_.num_faces(), 0);
  clock_ = 0;
  grid_.clear();
  clear_failed();
  heap_ = {};
  immediate_.clear();
}

void Growth::adopt(const Growth& other, const std::vector<std::uint8_t>& cluster_group,
                   std::uint8_t group) {
  for (Face f : mesh_.faces()) {
    const std::size_t i = f.idx();
    const Index c = other.face_cluster[i];
    if (c >= cluster_group.size() || cluster_group[c] != group) continue;
    face_cluster[i] = c;
    uv[i] = other.uv[i];
    by_criteria[i] = other.by_criteria[i];
    added_at_[i] = other.added_at_[i];
    steps_[i] = other.steps_[i];
    for (Halfedge h : mesh_.halfedges(f))
      seam[mesh_.edge(h).idx()] = other.seam[mesh_.edge(h).idx()];
  }
}

void Growth::plant(Index c, Face f, const Uv3& flattening, const Eigen::Vector2d& aspect) {
  if (aspect_.size() <= c) aspect_.resize(c + 1, Eigen::Vector2d::Ones());
  aspect_[c] = aspect;
  if (radius_.size() <= c) radius_.resize(c + 1, 0.0);
  // Faces larger than the cap (a low-poly mesh: each side of a 10 × 1 × 1 box is two triangles)
  // would keep every cluster to its centre face alone, and a single triangle maps to a rectangle
  // only with a vertex inserted and much stretch: the cap is at least twice that face's longest
  // edge. On meshes whose faces are small against the cap it does not change.
  radius_[c] = options_.max_radius > 0.0
                   ? std::max(options_.max_radius, 2.0 * mesh::longest_edge(mesh_, f))
                   : 0.0;
  Candidate cand;
  cand.uv = flattening;
  add(c, f, cand, false);
}

Face Growth::glue_neighbour(Index c, Face f, int k) const {
  const Halfedge h = mesh_.halfedges(f)[k];
  if (cache_.feature[mesh_.edge(h).idx()] != 0) return {};
  const Face g = mesh_.face(mesh_.opposite(h));
  if (!g.is_valid() || face_cluster[g.idx()] != c) return {};
  return g;
}

int Growth::glued_edges(Index c, Face f, int out[3]) const {
  int n = 0;
  std::uint64_t when[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const Face g = glue_neighbour(c, f, k);
    if (!g.is_valid()) continue;
    // Insertion by recency: most recently added neighbour first (§4.2 cases 2 and 3).
    int i = n++;
    for (; i > 0 && when[i - 1] < added_at_[g.idx()]; --i) {
      out[i] = out[i - 1];
      when[i] = when[i - 1];
    }
    out[i] = k;
    when[i] = added_at_[g.idx()];
  }
  return n;
}

Eigen::Vector2d Growth::uv_of(Face g, Vertex v) const {
  return uv[g.idx()][mesh_.corner_index(g, v)];
}

double Growth::chessboard(Index c, const Eigen::Vector2d& p) const {
  // Eq. (1) with the frame's rotation already applied to the coordinates.
  return std::max(std::abs(p.x()) / aspect_[c].x(), std::abs(p.y()) / aspect_[c].y());
}

bool Growth::flatten_case1(Index c, Face f, int k, Candidate& out, bool lookahead) const {
  const Face g = glue_neighbour(c, f, k);
  if (!g.is_valid()) return false;
  const auto v = mesh_.vertices(f);
  const auto p = cache_.points(f);
  const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
  out.uv[k] = uv_of(g, v[k]);
  out.uv[k1] = uv_of(g, v[k1]);
  const Eigen::Vector2d rigid = unfold(out.uv[k], out.uv[k1], p[k], p[k1], p[k2]);
  out.glued = static_cast<std::uint8_t>(1U << k);
  out.inherits_all = false;
  if (!lookahead) {
    out.uv[k2] = rigid;
    out.distance = chessboard(c, centroid(out.uv));
    return true;
  }
  // Look-ahead of Sorkine et al. 2002: average the unfoldings of the free vertex from every
  // frontier face that shares it; only those on the same sheet (nearby), so a seam elsewhere in
  // the cluster does not pull the vertex across the domain.
  Eigen::Vector2d sum = rigid;
  int count = 1;
  const Vertex free = v[k2];
  const double reach = 2.0 * cache_.edge_scale[f.idx()];
  mesh_.for_each_outgoing(free, [&](Halfedge out_h) {
    const Face other = mesh_.face(out_h);
    if (!other.is_valid() || other == f || face_cluster[other.idx()] != kInvalidIndex) return;
    const auto ov = mesh_.vertices(other);
    int glued = 0, hinge = -1;
    for (int j = 0; j < 3; ++j)
      if (glue_neighbour(c, other, j).is_valid()) {
        ++glued;
        hinge = j;
      }
    if (glued != 1 || ov[(hinge + 2) % 3] != free) return;
    const Face og = glue_neighbour(c, other, hinge);
    const auto op = cache_.points(other);
    const Eigen::Vector2d q = unfold(uv_of(og, ov[hinge]), uv_of(og, ov[(hinge + 1) % 3]),
                                     op[hinge], op[(hinge + 1) % 3], op[(hinge + 2) % 3]);
    if ((q - rigid).norm() < reach) {
      sum += q;
      ++count;
    }
  });
  out.uv[k2] = sum / count;
  out.distance = chessboard(c, centroid(out.uv));
  // The average can flip the face where the rigid unfolding never does; keep the rigid one then.
  if (mesh::orient2(out.uv[0], out.uv[1], out.uv[2]) <= 0.0) {
    out.uv[k2] = rigid;
    out.distance = chessboard(c, centroid(out.uv));
  }
  return true;
}

bool Growth::fan_closes(Index c, Face f, int k1, int k2) const {
  // The common vertex b of edges k1 and k2; walk counter-clockwise around b from f through glued
  // edges of c. Gluing both edges keeps the cut cluster a disk only if the walk comes back to f.
  const int b = (k1 + 1) % 3 == k2 ? k2 : k1;
  const Halfedge start = mesh_.halfedges(f)[b];  // b → next corner
  Halfedge h = mesh_.ccw_rotated(start);
  for (std::size_t guard = 0; guard < 4096; ++guard) {
    const Face g = mesh_.face(h);
    if (!g.is_valid() || face_cluster[g.idx()] != c) return false;
    const Halfedge next = mesh_.ccw_rotated(h);
    if (next == start) return true;
    const Edge crossed = mesh_.edge(mesh_.prev(h));
    if (seam[crossed.idx()] != 0 || cache_.feature[crossed.idx()] != 0) return false;
    h = next;
  }
  return false;
}

bool Growth::flatten_inherit(Index c, Face f, int k1, int k2, Candidate& out) const {
  const Face g1 = glue_neighbour(c, f, k1);
  const Face g2 = glue_neighbour(c, f, k2);
  if (!g1.is_valid() || !g2.is_valid() || !fan_closes(c, f, k1, k2)) return false;
  const auto v = mesh_.vertices(f);
  for (int j = 0; j < 3; ++j) {
    const bool on_k1 = j == k1 || j == (k1 + 1) % 3;
    out.uv[j] = uv_of(on_k1 ? g1 : g2, v[j]);
  }
  out.glued = static_cast<std::uint8_t>((1U << k1) | (1U << k2));
  out.inherits_all = true;
  out.distance = chessboard(c, centroid(out.uv));
  return true;
}

bool Growth::evaluate(Index c, Face f, bool ignore_criteria, Candidate& out) const {
  last_smooth_ = false;
  int glued[3];
  const int n = glued_edges(c, f, glued);
  if (n == 0) return false;
  if (n >= 2) {
    if (flatten_inherit(c, f, glued[0], glued[1], out) && passes(c, f, out, ignore_criteria))
      return true;
    // The paper's fallback to case 1 cuts a seam into the cluster; under the criteria that slit
    // and its flap cost more rectangularity than the face is worth, so only the final growth,
    // which must place every face, takes it.
    if (!ignore_criteria && !options_.seam_fallback) return false;
    if (ignore_criteria && !final_seams_) return false;
  }
  // One glued edge whose opposite vertex c has already would pinch c there: c would touch
  // itself at that vertex around a pocket, which can later be filled only through a seam. A
  // seam, or a pinch, is a slit in the chart that Phase II opens onto a side of its rectangle,
  // squashing the faces around it (on gargoyle and dragon most of the stretch came from
  // those). So only the seam pass of the final growth may pinch.
  if (n == 1 && !(ignore_criteria && final_seams_) &&
      touches(mesh_, face_cluster, c, f, mesh_.vertices(f)[(glued[0] + 2) % 3])) {
    // Not a final border: the face may join as a case-2 notch once its neighbour has.
    last_smooth_ = true;
    return false;
  }
  return flatten_case1(c, f, glued[0], out) &&
         (ignore_criteria || passes(c, f, out, ignore_criteria));
}

bool Growth::passes(Index c, Face f, const Candidate& cand, bool ignore_criteria) const {
  const double d = distortion(cache_.points(f), cand.uv);
  if (ignore_criteria) return std::isfinite(d);
  if (!(d <= options_.stretch_bound)) return false;
  if (!cand.inherits_all && radius_[c] > 0.0 && cand.distance > radius_[c]) return false;
  if (folds_over(c, f, cand)) return false;
  // A case-2 face fills a notch: it can only make the border smoother.
  if (!cand.inherits_all && breaks_smoothness(c, f, cand)) {
    last_smooth_ = true;
    return false;
  }
  return true;
}

bool Growth::folds_over(Index c, Face f, const Candidate& cand) const {
  const auto v = mesh_.vertices(f);
  for (int k = 0; k < 3; ++k) {
    if ((cand.glued >> k) & 1U) continue;
    const Eigen::Vector2d& a = cand.uv[k];
    const Eigen::Vector2d& b = cand.uv[(k + 1) % 3];
    bool crossed = false;
    grid_.query(c, GridKind::kBoundary, a.cwiseMin(b), a.cwiseMax(b), [&](const GridEntry& e) {
      if (crossed || !segments_cross(a, b, e.a, e.b)) return;
      const Halfedge h(e.h);
      const Face g = mesh_.face(h);
      const Face across = mesh_.face(mesh_.opposite(h));
      if (across.is_valid() && face_cluster[across.idx()] == c && seam[mesh_.edge(h).idx()] == 0)
        return;  // no longer on the boundary
      const Vertex p = mesh_.from_vertex(h), q = mesh_.to_vertex(h);
      if (p == v[k] || p == v[(k + 1) % 3] || q == v[k] || q == v[(k + 1) % 3]) {
        // Sharing a vertex: touching there is fine, unless the cut made it another point.
        if ((p == v[k] && uv_of(g, p) == a) || (q == v[k] && uv_of(g, q) == a) ||
            (p == v[(k + 1) % 3] && uv_of(g, p) == b) || (q == v[(k + 1) % 3] && uv_of(g, q) == b))
          return;
      }
      crossed = true;
    });
    if (crossed) return true;
  }
  return false;
}

bool Growth::breaks_smoothness(Index c, Face f, const Candidate& cand) const {
  const Eigen::Vector2d p = centroid(cand.uv);
  // Only final edges next to the candidate count; the reach follows the local triangle size so
  // that adaptive meshes are treated alike everywhere.
  const double r = 1.0 * cache_.edge_scale[f.idx()];
  const Eigen::Vector2d reach(r, r);
  bool breaks = false;
  grid_.query(c, GridKind::kFinal, p - reach, p + reach, [&](const GridEntry& e) {
    if (breaks) return;
    const Eigen::Vector2d& m = e.a;
    const Eigen::Vector2d d = p - m;
    const double len = d.norm();
    if (len > r || len == 0.0) return;
    const Halfedge h(e.h);
    const Face across = mesh_.face(mesh_.opposite(h));
    if (across.is_valid() && face_cluster[across.idx()] == c && seam[mesh_.edge(h).idx()] == 0)
      return;
    // The candidate's own shared edges were made final when it failed before; they must not
    // keep it out for good once it passes the other tests.
    if (across == f) return;
    // The outward normal quantized to the frame's axes: the axis whose term of eq. (1) wins.
    const double qu = m.x() / aspect_[c].x(), qv = m.y() / aspect_[c].y();
    const Eigen::Vector2d n = std::abs(qu) >= std::abs(qv) ? Eigen::Vector2d(qu >= 0 ? 1 : -1, 0)
                                                           : Eigen::Vector2d(0, qv >= 0 ? 1 : -1);
    breaks = d.dot(n) > options_.cos_smoothness * len;
  });
  return breaks;
}

void Growth::mark_final(Index c, Halfedge h) {
  const Face g = mesh_.face(h);
  const Eigen::Vector2d m = 0.5 * (uv_of(g, mesh_.from_vertex(h)) + uv_of(g, mesh_.to_vertex(h)));
  grid_.insert(c, GridKind::kFinal, m, m, h.idx());
}

void Growth::add(Index c, Face f, const Candidate& cand, bool ignore_criteria) {
  face_cluster[f.idx()] = c;
  uv[f.idx()] = cand.uv;
  by_criteria[f.idx()] = ignore_criteria ? 0 : 1;
  added_at_[f.idx()] = ++clock_;
  const auto hs = mesh_.halfedges(f);
  std::uint32_t steps = 0;
  if (ignore_criteria) {
    steps = std::numeric_limits<std::uint32_t>::max();
    for (int k = 0; k < 3; ++k)
      if (((cand.glued >> k) & 1U) != 0)
        steps = std::min(steps, steps_[mesh_.face(mesh_.opposite(hs[k])).idx()]);
    steps = steps == std::numeric_limits<std::uint32_t>::max() ? 0 : steps + 1;
  }
  steps_[f.idx()] = steps;
  for (int k = 0; k < 3; ++k) {
    const Halfedge h = hs[k];
    const Face nb = mesh_.face(mesh_.opposite(h));
    const bool glued = ((cand.glued >> k) & 1U) != 0;
    if (!glued) {
      if (nb.is_valid() && face_cluster[nb.idx()] == c) seam[mesh_.edge(h).idx()] = 1;
      grid_.insert(c, GridKind::kBoundary, cand.uv[k], cand.uv[(k + 1) % 3], h.idx());
    } else {
      // The neighbour's edge is interior now; dropping it keeps the fold-over queries short.
      grid_.erase(c, GridKind::kBoundary, cand.uv[k], cand.uv[(k + 1) % 3],
                  mesh_.opposite(h).idx());
    }
    // Creases fence clusters already; only borders the criteria drew are final (§4.3).
    if (!nb.is_valid() || cache_.feature[mesh_.edge(h).idx()] != 0) continue;
    const Index other = face_cluster[nb.idx()];
    if (other != kInvalidIndex && other != c) {
      mark_final(c, h);
      mark_final(other, mesh_.opposite(h));
    } else if (other == kInvalidIndex && failed(c, nb)) {
      mark_final(c, h);
    }
  }
  schedule_neighbours(c, f);
}

bool Growth::failed(Index c, Face f) const {
  const auto& slots = failed_for_[f.idx()];
  if (slots[0] == c || slots[1] == c) return true;
  return slots[1] != kInvalidIndex &&
         failed_more_.count(static_cast<std::uint64_t>(c) << 32 | f.idx()) != 0;
}

void Growth::clear_failed() {
  failed_for_.assign(mesh_.num_faces(), {kInvalidIndex, kInvalidIndex});
  failed_more_.clear();
}

void Growth::reject(Index c, Face f, bool final_border) {
  auto& slots = failed_for_[f.idx()];
  if (slots[0] == kInvalidIndex || slots[0] == c) {
    slots[0] = c;
  } else if (slots[1] == kInvalidIndex || slots[1] == c) {
    slots[1] = c;
  } else {
    failed_more_.insert(static_cast<std::uint64_t>(c) << 32 | f.idx());
  }
  if (!final_border) return;
  const auto hs = mesh_.halfedges(f);
  for (int k = 0; k < 3; ++k)
    if (glue_neighbour(c, f, k).is_valid()) mark_final(c, mesh_.opposite(hs[k]));
}

void Growth::schedule_neighbours(Index c, Face f) {
  const auto hs = mesh_.halfedges(f);
  for (int k = 0; k < 3; ++k) {
    if (cache_.feature[mesh_.edge(hs[k]).idx()] != 0) continue;
    const Halfedge o = mesh_.opposite(hs[k]);
    const Face nb = mesh_.face(o);
    if (!nb.is_valid() || face_cluster[nb.idx()] != kInvalidIndex) continue;
    int glued = 0;
    for (int j = 0; j < 3; ++j) glued += glue_neighbour(c, nb, j).is_valid() ? 1 : 0;
    if (glued >= 2) {
      immediate_.emplace_back(c, nb.idx());
      continue;
    }
    const auto nhs = mesh_.halfedges(nb);
    const int j = nhs[0] == o ? 0 : nhs[1] == o ? 1 : 2;
    // The queue only needs the distance: the rigid unfolding gives it without the look-ahead,
    // which evaluate() adds when the face comes up.
    Candidate cand;
    if (flatten_case1(c, nb, j, cand, false)) heap_.push({key(c, nb, cand.distance), c, nb.idx()});
  }
}

double Growth::key(Index c, Face f, double distance) const {
  if (!final_) return distance;
  // The final growth fills the gaps by face steps from the clusters, as a breadth-first front:
  // ordered by distance alone, one cluster whose frame runs along a thin gap would take the
  // whole gap as a long thin arm, which Phase II then squashes onto one side of its rectangle.
  std::uint32_t steps = std::numeric_limits<std::uint32_t>::max();
  for (Halfedge h : mesh_.halfedges(f)) {
    const Face g = mesh_.face(mesh_.opposite(h));
    if (g.is_valid() && face_cluster[g.idx()] == c) steps = std::min(steps, steps_[g.idx()]);
  }
  return static_cast<double>(steps) + 1.0 + std::min(0.999, distance / distance_scale_);
}

void Growth::rebuild_grid() {
  grid_.clear();
  for (Face f : mesh_.faces()) {
    const Index c = face_cluster[f.idx()];
    if (c == kInvalidIndex) continue;
    const auto hs = mesh_.halfedges(f);
    for (int k = 0; k < 3; ++k) {
      const Halfedge h = hs[k];
      const Face nb = mesh_.face(mesh_.opposite(h));
      const Index other = nb.is_valid() ? face_cluster[nb.idx()] : kInvalidIndex;
      if (other != c || seam[mesh_.edge(h).idx()] != 0)
        grid_.insert(c, GridKind::kBoundary, uv[f.idx()][k], uv[f.idx()][(k + 1) % 3], h.idx());
      if (other != kInvalidIndex && other != c && cache_.feature[mesh_.edge(h).idx()] == 0)
        mark_final(c, h);
    }
  }
}

void Growth::retry_frontier(double cos_smoothness) {
  // A face turned down early, when its cluster looked different, may pass now. The clusters
  // were re-aligned since they grew: their edges go back into the grid in their new frames.
  rebuild_grid();
  clear_failed();
  for (Face f : mesh_.faces())
    if (face_cluster[f.idx()] != kInvalidIndex) schedule_neighbours(face_cluster[f.idx()], f);
  const double kept = std::exchange(options_.cos_smoothness, cos_smoothness);
  grow(false);
  options_.cos_smoothness = kept;
}

void Growth::grow(bool ignore_criteria) {
  final_ = ignore_criteria;
  if (ignore_criteria) {
    // The final growth of §4.6 starts from every cluster's current frontier.
    for (Face f : mesh_.faces())
      if (face_cluster[f.idx()] != kInvalidIndex) schedule_neighbours(face_cluster[f.idx()], f);
  }
  Candidate cand;
  while (!immediate_.empty() || !heap_.empty()) {
    if (!immediate_.empty()) {
      const auto [c, fi] = immediate_.back();
      immediate_.pop_back();
      const Face f(fi);
      if (face_cluster[fi] != kInvalidIndex) continue;
      // A case-2 face that passes joins at once, ahead of the queue (§4.2); one that fails is
      // queued again as case 1 about the edge it shares with the most recent face.
      int glued[3];
      if (glued_edges(c, f, glued) < 2) continue;
      if (flatten_inherit(c, f, glued[0], glued[1], cand) && passes(c, f, cand, ignore_criteria)) {
        add(c, f, cand, ignore_criteria);
      } else if (((ignore_criteria && final_seams_) || options_.seam_fallback) &&
                 flatten_case1(c, f, glued[0], cand, false)) {
        heap_.push({key(c, f, cand.distance), c, fi});
      } else {
        reject(c, f, true);
      }
      continue;
    }
    const Entry e = heap_.top();
    heap_.pop();
    const Face f(e.face);
    if (face_cluster[e.face] != kInvalidIndex) continue;
    if (evaluate(e.cluster, f, ignore_criteria, cand)) {
      add(e.cluster, f, cand, ignore_criteria);
    } else if (!ignore_criteria) {
      reject(e.cluster, f, !last_smooth_);
    }
  }
}

}  // namespace rectatlas::cluster::detail
