#include "cluster/border_editor.h"

#include <rectatlas/mesh/geometry2d.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace rectatlas::cluster::detail {

std::vector<std::uint8_t> seamed_clusters(const ClusterState& state) {
  const Mesh& mesh = state.mesh();
  const std::vector<Index>& face_cluster = state.face_cluster;
  const std::size_t clusters = face_cluster.empty()
                                   ? 0
                                   : 1 + static_cast<std::size_t>(*std::max_element(
                                             face_cluster.begin(), face_cluster.end()));
  std::vector<std::uint8_t> seamed(clusters, 0);
  for (Edge e : mesh.edges()) {
    const Face f = mesh.face(mesh.halfedge(e, 0));
    if (state.seam[e.idx()] != 0 && f.is_valid()) seamed[face_cluster[f.idx()]] = 1;
  }
  return seamed;
}

void commit(const Redrawn& r, const ClusterGroup& g, ClusterState& state) {
  for (int m = 0; m < g.size(); ++m) {
    const auto i = static_cast<std::size_t>(m);
    for (std::size_t k = 0; k < r.faces[i].size(); ++k) {
      const Face f = r.faces[i][k];
      state.uv[f.idx()] = r.uv[i][k];
      state.face_cluster[f.idx()] = g[m];
      state.by_criteria[f.idx()] = 0;
    }
  }
}

BorderEditor::BorderEditor(const ClusterState& state, double max_distortion)
    : cache_(state.cache),
      mesh_(state.mesh()),
      cluster_(state.face_cluster),
      uv_(state.uv),
      max_distortion_(max_distortion),
      dist_(mesh_.num_vertices(), std::numeric_limits<double>::infinity()),
      via_(mesh_.num_vertices(), kInvalidIndex),
      vertex_stamp_(mesh_.num_vertices(), 0),
      vertex_uv_(mesh_.num_vertices()),
      on_path_(mesh_.num_edges(), 0),
      side_(mesh_.num_faces(), kInvalidIndex),
      face_stamp_(mesh_.num_faces(), 0),
      free_index_(mesh_.num_vertices(), kInvalidIndex),
      face_mark_(mesh_.num_faces(), 0),
      inside_stamp_(mesh_.num_vertices(), 0),
      inside_(mesh_.num_vertices(), 0) {}

bool BorderEditor::is_junction(Vertex v) const {
  Index first = kInvalidIndex, second = kInvalidIndex;
  int borders = 0;
  bool junction = false;
  mesh_.for_each_outgoing(v, [&](Halfedge h) {
    const Index c = cluster_across(h);
    if (c == kInvalidIndex || cache_.feature[mesh_.edge(h).idx()] != 0) junction = true;
    if (c == kInvalidIndex || c == first || c == second) {
    } else if (first == kInvalidIndex) {
      first = c;
    } else if (second == kInvalidIndex) {
      second = c;
    } else {
      junction = true;
    }
    borders += is_border(mesh_.edge(h)) ? 1 : 0;
  });
  return junction || (borders != 0 && borders != 2);
}

Edge BorderEditor::next_border(Vertex v, Edge e) const {
  Edge next;
  mesh_.for_each_outgoing(v, [&](Halfedge h) {
    if (mesh_.edge(h) != e && is_border(mesh_.edge(h))) next = mesh_.edge(h);
  });
  return next;
}

Vertex BorderEditor::follow(Vertex v, Edge e, std::vector<Edge>* edges, bool& closed) const {
  for (Edge at = e; !is_junction(v);) {
    const Edge next = next_border(v, at);
    if (!next.is_valid() || next == e) {
      closed = true;
      break;
    }
    if (edges != nullptr) edges->push_back(next);
    at = next;
    v = other_end(next, v);
  }
  return v;
}

const std::vector<Face>& BorderEditor::select(const ClusterGroup& g, Face start) {
  group_ = g;
  faces_.clear();
  ++stamp_;
  face_stamp_[start.idx()] = stamp_;
  faces_.push_back(start);
  for (std::size_t i = 0; i < faces_.size(); ++i)
    for (Halfedge h : mesh_.halfedges(faces_[i])) {
      const Face f = mesh_.face(mesh_.opposite(h));
      if (f.is_valid() && face_stamp_[f.idx()] != stamp_ && g.has(cluster_[f.idx()])) {
        face_stamp_[f.idx()] = stamp_;
        faces_.push_back(f);
      }
    }
  region_ = stamp_;
  return faces_;
}

bool BorderEditor::passable(Vertex v) {
  if (inside_stamp_[v.idx()] == region_) return inside_[v.idx()] != 0;
  bool ok = true;
  mesh_.for_each_outgoing(v, [&](Halfedge h) { ok = ok && group_.has(cluster_across(h)); });
  inside_stamp_[v.idx()] = region_;
  inside_[v.idx()] = ok ? 1 : 0;
  return ok;
}

std::size_t BorderEditor::dijkstra(Vertex source, std::span<const Vertex> ends, bool all,
                                   std::vector<Index>& via) {
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const auto is_end = [&](Index v) {
    return std::find_if(ends.begin(), ends.end(), [&](Vertex t) { return t.idx() == v; }) !=
           ends.end();
  };
  touched_.clear();
  dist_[source.idx()] = 0.0;
  touched_.push_back(source.idx());
  queue.push({0.0, source.idx()});
  std::size_t reached = 0;
  while (!queue.empty() && (all || reached < ends.size())) {
    // Named, not a structured binding: the lambda below captures them.
    const double d = queue.top().first;
    const Index vi = queue.top().second;
    queue.pop();
    if (d > dist_[vi]) continue;
    if (is_end(vi)) {
      ++reached;
      continue;
    }
    mesh_.for_each_outgoing(Vertex(vi), [&](Halfedge h) {
      const Vertex w = mesh_.to_vertex(h);
      if (!group_.has(cluster_across(h)) || !group_.has(cluster_across(mesh_.opposite(h))) ||
          !(is_end(w.idx()) || passable(w)))
        return;
      const double nd = d + (mesh_.position(w) - mesh_.position(Vertex(vi))).norm();
      if (nd < dist_[w.idx()]) {
        if (std::isinf(dist_[w.idx()])) touched_.push_back(w.idx());
        dist_[w.idx()] = nd;
        via[w.idx()] = h.idx();
        queue.push({nd, w.idx()});
      }
    });
  }
  return reached;
}

void BorderEditor::trace_back(Vertex v, Vertex source, const std::vector<Index>& via,
                              std::vector<Edge>& path) const {
  while (v != source) {
    const Halfedge h(via[v.idx()]);
    path.push_back(mesh_.edge(h));
    v = mesh_.from_vertex(h);
  }
}

double BorderEditor::shortest_paths(Vertex source, std::span<const Vertex> targets,
                                    std::vector<Edge>& path) {
  dijkstra(source, targets, false, via_);
  double length = 0.0;
  for (Vertex t : targets) length += dist_[t.idx()];
  if (std::isfinite(length))
    for (Vertex t : targets) trace_back(t, source, via_, path);
  for (Index v : touched_) dist_[v] = std::numeric_limits<double>::infinity();
  return length;
}

void BorderEditor::grow_tree(Vertex root, std::span<const Vertex> ends, PathTree& tree) {
  tree.root = root;
  tree.via.resize(mesh_.num_vertices());
  tree.reached.resize(mesh_.num_vertices());
  ++tree.stamp;
  dijkstra(root, ends, true, tree.via);
  for (Index v : touched_) {
    tree.reached[v] = tree.stamp;
    dist_[v] = std::numeric_limits<double>::infinity();
  }
}

bool BorderEditor::path_to_root(const PathTree& tree, Vertex v, std::vector<Edge>& path) const {
  if (tree.reached[v.idx()] != tree.stamp) return false;
  trace_back(v, tree.root, tree.via, path);
  return true;
}

std::size_t BorderEditor::label(const std::vector<Edge>& path) {
  for (Edge e : path) on_path_[e.idx()] = 1;
  for (Face f : faces_) side_[f.idx()] = kInvalidIndex;
  const auto refuse = [&] {
    for (Edge e : path) on_path_[e.idx()] = 0;
    return std::size_t{0};
  };
  for (Face seed : faces_) {
    if (side_[seed.idx()] != kInvalidIndex) continue;
    // One piece of the group cut along the path; every face on the outer border votes.
    std::vector<Face> piece{seed};
    side_[seed.idx()] = kNone;
    Index vote = kNone;
    bool conflict = false;
    for (std::size_t i = 0; i < piece.size(); ++i)
      for (Halfedge h : mesh_.halfedges(piece[i])) {
        const Face g = mesh_.face(mesh_.opposite(h));
        const bool inner = g.is_valid() && face_stamp_[g.idx()] == region_;
        if (!inner) {
          const Index c = cluster_[piece[i].idx()];
          conflict = conflict || (vote != kNone && vote != c);
          vote = c;
        } else if (on_path_[mesh_.edge(h).idx()] == 0 && side_[g.idx()] == kInvalidIndex) {
          side_[g.idx()] = kNone;
          piece.push_back(g);
        }
      }
    if (conflict || vote == kNone) return refuse();
    for (Face f : piece) side_[f.idx()] = vote;
  }
  for (Edge e : path) on_path_[e.idx()] = 0;
  return check_sides(kInvalidIndex);
}

std::size_t BorderEditor::merge(Index from, Index into) {
  for (Face f : faces_) side_[f.idx()] = into;
  return check_sides(from);
}

std::size_t BorderEditor::check_sides(Index emptied) {
  std::size_t moved = 0;
  for (Face f : faces_) {
    if (side_[f.idx()] == cluster_[f.idx()]) continue;
    ++moved;
    // A crease inside a cluster would be a seam.
    for (Halfedge h : mesh_.halfedges(f)) {
      const Face g = mesh_.face(mesh_.opposite(h));
      if (g.is_valid() && cache_.feature[mesh_.edge(h).idx()] != 0 &&
          face_stamp_[g.idx()] == region_ && side_[g.idx()] == side_[f.idx()])
        return 0;
    }
  }
  for (int i = 0; i < group_.size() && moved > 0; ++i)
    if (group_[i] != emptied && euler(group_[i]) != 1) return 0;
  return moved;
}

bool BorderEditor::flatten(Redrawn& out) {
  for (int i = 0; i < group_.size(); ++i) {
    // Around the joiners first, the whole cluster when that flips (wider bands in between were
    // 3x faster on the 1M creature's straightening but split one of its charts: docs/scaling.md).
    bool ok = false;
    for (int rings : {2, -1}) {
      out.faces[i].clear();
      if ((ok = flatten_side(group_[i], rings, out.faces[i], out.uv[i]))) break;
    }
    if (!ok) return false;
  }
  return true;
}

// Euler characteristic of the faces given side k as the cluster they would make (no seams:
// every edge between two of them is glued), counting real vertices: 1 for a connected set is
// a disk that touches itself nowhere.
long BorderEditor::euler(Index k) {
  ++stamp_;
  long v = 0, f = 0, inner = 0;
  for (Face x : faces_) {
    if (side_[x.idx()] != k) continue;
    ++f;
    for (Halfedge h : mesh_.halfedges(x)) {
      const Vertex p = mesh_.to_vertex(h);
      if (vertex_stamp_[p.idx()] != stamp_) {
        vertex_stamp_[p.idx()] = stamp_;
        ++v;
      }
      const Face g = mesh_.face(mesh_.opposite(h));
      if (g.is_valid() && face_stamp_[g.idx()] == region_ && side_[g.idx()] == k) ++inner;
    }
  }
  // inner counts each edge between two faces of the side twice.
  return v - (3 * f - inner / 2) + f;
}

// New flattenings for side k: of the faces that join it and of the faces of k within `rings`
// face rings of them (all of k when rings < 0), from a least-squares conformal map (Lévy et
// al. 2002) with the corners of k's other faces pinned where they are. Where k's flattening
// wraps around a saddle vertex on its border, the joiners alone would have to flip.
bool BorderEditor::flatten_side(Index k, int rings, std::vector<Face>& solved,
                                std::vector<Uv3>& out) {
  ++stamp_;
  const std::uint64_t in_solve = stamp_;
  std::vector<Face> staying;
  for (Face x : faces_) {
    if (side_[x.idx()] != k) continue;
    if (cluster_[x.idx()] == k) staying.push_back(x);
    if (cluster_[x.idx()] != k || rings < 0) {
      solved.push_back(x);
      face_mark_[x.idx()] = in_solve;
    }
  }
  // The rings of k's faces around the joiners, by vertex adjacency; each vertex's fan is visited
  // once (a second visit adds nothing, and a vertex of a thousand faces would be visited by each).
  for (int ring = 0, begin = 0; ring < rings; ++ring) {
    const auto end = static_cast<int>(solved.size());
    for (int i = begin; i < end; ++i)
      for (Vertex v : mesh_.vertices(solved[static_cast<std::size_t>(i)])) {
        if (vertex_stamp_[v.idx()] == in_solve) continue;
        vertex_stamp_[v.idx()] = in_solve;
        mesh_.for_each_outgoing(v, [&](Halfedge h) {
          const Face g = mesh_.face(h);
          if (g.is_valid() && face_mark_[g.idx()] != in_solve && face_stamp_[g.idx()] == region_ &&
              side_[g.idx()] == k) {
            face_mark_[g.idx()] = in_solve;
            solved.push_back(g);
          }
        });
      }
    begin = end;
  }
  ++stamp_;
  bool pinned = false;
  for (Face x : staying) {
    if (face_mark_[x.idx()] == in_solve) continue;
    const auto vs = mesh_.vertices(x);
    for (int j = 0; j < 3; ++j) {
      vertex_stamp_[vs[j].idx()] = stamp_;
      vertex_uv_[vs[j].idx()] = uv_[x.idx()][j];
      pinned = true;
    }
  }
  if (!pinned && !staying.empty()) pin_two(staying);
  std::vector<Vertex> free;
  for (Face x : solved)
    for (Vertex v : mesh_.vertices(x))
      if (vertex_stamp_[v.idx()] != stamp_ && free_index_[v.idx()] == kInvalidIndex) {
        free_index_[v.idx()] = static_cast<Index>(free.size());
        free.push_back(v);
      }
  const bool ok = free.empty() || solve_conformal(solved, free);
  for (Vertex v : free) free_index_[v.idx()] = kInvalidIndex;
  if (!ok) return false;
  out.resize(solved.size());
  for (std::size_t i = 0; i < solved.size(); ++i) {
    const auto vs = mesh_.vertices(solved[i]);
    for (int j = 0; j < 3; ++j) out[i][j] = vertex_uv_[vs[j].idx()];
    if (!(distortion(cache_.points(solved[i]), out[i]) <= max_distortion_)) return false;
  }
  return true;
}

// Pins two far-apart corners of faces staying in their cluster where its flattening has them,
// which keeps the map's scale and rotation.
void BorderEditor::pin_two(const std::vector<Face>& faces) {
  const Face first = faces.front();
  const Vertex a = mesh_.vertices(first)[0];
  Face far_face = first;
  int far_corner = 0;
  double far = -1.0;
  for (Face x : faces)
    for (int j = 0; j < 3; ++j) {
      const double d = (mesh_.position(mesh_.vertices(x)[j]) - mesh_.position(a)).squaredNorm();
      if (d > far) {
        far = d;
        far_face = x;
        far_corner = j;
      }
    }
  vertex_stamp_[a.idx()] = stamp_;
  vertex_uv_[a.idx()] = uv_[first.idx()][0];
  const Vertex b = mesh_.vertices(far_face)[far_corner];
  vertex_stamp_[b.idx()] = stamp_;
  vertex_uv_[b.idx()] = uv_[far_face.idx()][far_corner];
}

// Solves for the free vertices' coordinates (into vertex_uv_) minimizing the conformal energy
// of the faces, every other vertex pinned where vertex_uv_ has it.
bool BorderEditor::solve_conformal(const std::vector<Face>& faces,
                                   const std::vector<Vertex>& free) {
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> entries;
  const auto rows = static_cast<Eigen::Index>(2 * faces.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(rows);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Uv3 local = flatten_alone(cache_.points(faces[i]));
    const Eigen::Vector2d e1 = local[1] - local[0], e2 = local[2] - local[0];
    const double twice_area = mesh::cross2(e1, e2);
    if (!(twice_area > 0.0)) return false;
    const double weight = std::sqrt(0.5 * twice_area);
    const auto vs = mesh_.vertices(faces[i]);
    const auto r = static_cast<Eigen::Index>(2 * i);
    for (int j = 0; j < 3; ++j) {
      // The gradient of corner j's barycentric coordinate; ∇v = rot90(∇u) for a conformal map.
      const Eigen::Vector2d e = local[(j + 2) % 3] - local[(j + 1) % 3];
      const Eigen::Vector2d g = Eigen::Vector2d(-e.y(), e.x()) * (weight / twice_area);
      const Index fi = free_index_[vs[j].idx()];
      if (fi == kInvalidIndex) {
        const Eigen::Vector2d& p = vertex_uv_[vs[j].idx()];
        rhs[r] -= p.x() * g.x() - p.y() * g.y();
        rhs[r + 1] -= p.x() * g.y() + p.y() * g.x();
        continue;
      }
      const Eigen::Index cu = 2 * static_cast<Eigen::Index>(fi), cv = cu + 1;
      entries.emplace_back(r, cu, g.x());
      entries.emplace_back(r, cv, -g.y());
      entries.emplace_back(r + 1, cu, g.y());
      entries.emplace_back(r + 1, cv, g.x());
    }
  }
  Eigen::SparseMatrix<double> m(rows, static_cast<Eigen::Index>(2 * free.size()));
  m.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> normal = m.transpose() * m;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd x = solver.solve(m.transpose() * rhs);
  if (solver.info() != Eigen::Success || !x.allFinite()) return false;
  for (std::size_t i = 0; i < free.size(); ++i)
    vertex_uv_[free[i].idx()] = Eigen::Vector2d(x[2 * static_cast<Eigen::Index>(i)],
                                                x[2 * static_cast<Eigen::Index>(i) + 1]);
  return true;
}

}  // namespace rectatlas::cluster::detail
