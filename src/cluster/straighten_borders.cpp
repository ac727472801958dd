#include "cluster/straighten_borders.h"

#include <rectatlas/geometry.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>

namespace rectatlas::cluster::detail {
namespace {

struct Chain {
  Index a = kInvalidIndex, b = kInvalidIndex;  // the clusters on either side
  Vertex s, t;                                 // its ends
  std::vector<Edge> edges;
  bool closed = false;
};

// A straightened border: the faces that join each side, with their new flattenings.
struct Move {
  std::size_t moved = 0;  // faces that change cluster; 0: the border stays as it is
  std::vector<Face> to_a, to_b;
  std::vector<Uv3> uv_a, uv_b;
};

// Straightens one border at a time, reading the clusters without changing them. What it finds
// for the clusters a and b depends on their faces alone (of the others it only asks whether a
// face is in a or b), so borders of disjoint pairs can be worked on side by side.
class Straightener {
 public:
  Straightener(const MeshCache& cache, const std::vector<Index>& face_cluster,
               const std::vector<Uv3>& uv, double max_distortion)
      : cache_(cache),
        mesh_(cache.mesh),
        cluster_(face_cluster),
        uv_(uv),
        max_distortion_(max_distortion),
        dist_(mesh_.num_vertices(), std::numeric_limits<double>::infinity()),
        via_(mesh_.num_vertices(), kInvalidIndex),
        vertex_stamp_(mesh_.num_vertices(), 0),
        vertex_uv_(mesh_.num_vertices()),
        on_path_(mesh_.num_edges(), 0),
        side_(mesh_.num_faces(), kInvalidIndex),
        face_stamp_(mesh_.num_faces(), 0),
        free_index_(mesh_.num_vertices(), kInvalidIndex),
        face_mark_(mesh_.num_faces(), 0) {}

  //! The borders between two clusters, junction to junction, in the order of their first edge.
  std::vector<Chain> find_chains() const;
  //! The straightened border of `chain` into `move` (move.moved = 0 when it stays).
  void straighten(const Chain& chain, Move& move);

 private:
  Index cluster_across(Halfedge h) const {
    const Face g = mesh_.face(h);
    return g.is_valid() ? cluster_[g.idx()] : kInvalidIndex;
  }

  bool is_border(Edge e) const {
    const Halfedge h = mesh_.halfedge(e, 0);
    const Index p = cluster_across(h), q = cluster_across(mesh_.opposite(h));
    return p != kInvalidIndex && q != kInvalidIndex && p != q;
  }

  // Where a border chain must end: a third cluster, a crease, the mesh boundary, or a vertex
  // the two clusters meet at more than once.
  bool is_junction(Vertex v) const {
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

  // The border edge at v other than e, on a vertex that is no junction.
  Edge next_border(Vertex v, Edge e) const {
    Edge next;
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      if (mesh_.edge(h) != e && is_border(mesh_.edge(h))) next = mesh_.edge(h);
    });
    return next;
  }

  bool in_pair(Index c, const Chain& chain) const { return c == chain.a || c == chain.b; }

  // Whether the path may pass v: every face around it is in one of the two clusters.
  bool inside(Vertex v, const Chain& chain) const {
    if (v == chain.s || v == chain.t) return true;
    bool ok = true;
    mesh_.for_each_outgoing(v, [&](Halfedge h) { ok = ok && in_pair(cluster_across(h), chain); });
    return ok;
  }

  // The shortest edge path from s to t through the two clusters (Dijkstra) into `path`; its
  // length, or infinity when there is none.
  double shortest_path(const Chain& chain, std::vector<Edge>& path) {
    using Item = std::pair<double, Index>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    std::vector<Index> touched;
    dist_[chain.s.idx()] = 0.0;
    touched.push_back(chain.s.idx());
    queue.push({0.0, chain.s.idx()});
    while (!queue.empty()) {
      // Named, not a structured binding: the lambda below captures them.
      const double d = queue.top().first;
      const Index vi = queue.top().second;
      queue.pop();
      if (d > dist_[vi]) continue;
      if (vi == chain.t.idx()) break;
      mesh_.for_each_outgoing(Vertex(vi), [&](Halfedge h) {
        const Vertex w = mesh_.to_vertex(h);
        if (!in_pair(cluster_across(h), chain) ||
            !in_pair(cluster_across(mesh_.opposite(h)), chain) || !inside(w, chain))
          return;
        const double nd = d + (mesh_.position(w) - mesh_.position(Vertex(vi))).norm();
        if (nd < dist_[w.idx()]) {
          if (std::isinf(dist_[w.idx()])) touched.push_back(w.idx());
          dist_[w.idx()] = nd;
          via_[w.idx()] = h.idx();
          queue.push({nd, w.idx()});
        }
      });
    }
    const double length = dist_[chain.t.idx()];
    if (std::isfinite(length))
      for (Vertex v = chain.t; v != chain.s;) {
        const Halfedge h(via_[v.idx()]);
        path.push_back(mesh_.edge(h));
        v = mesh_.from_vertex(h);
      }
    for (Index v : touched) dist_[v] = std::numeric_limits<double>::infinity();
    return length;
  }

  // The faces of both clusters, by a flood from the chain.
  std::vector<Face> region(const Chain& chain) {
    std::vector<Face> faces;
    ++stamp_;
    const Face start = mesh_.face(mesh_.halfedge(chain.edges.front(), 0));
    face_stamp_[start.idx()] = stamp_;
    faces.push_back(start);
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (Halfedge h : mesh_.halfedges(faces[i])) {
        const Face g = mesh_.face(mesh_.opposite(h));
        if (g.is_valid() && face_stamp_[g.idx()] != stamp_ && in_pair(cluster_[g.idx()], chain)) {
          face_stamp_[g.idx()] = stamp_;
          faces.push_back(g);
        }
      }
    return faces;
  }

  // Euler characteristic of the faces given side k as the cluster they would make (no seams:
  // every edge between two of them is glued), counting real vertices: 1 for a connected set is
  // a disk that touches itself nowhere.
  long euler(const std::vector<Face>& faces, Index k) {
    ++stamp_;
    long v = 0, f = 0, inner = 0;
    for (Face x : faces) {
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
  bool flatten_side(const std::vector<Face>& faces, Index k, int rings, std::vector<Face>& solved,
                    std::vector<Uv3>& out) {
    ++stamp_;
    const std::uint64_t in_solve = stamp_;
    std::vector<Face> staying;
    for (Face x : faces) {
      if (side_[x.idx()] != k) continue;
      if (cluster_[x.idx()] == k) staying.push_back(x);
      if (cluster_[x.idx()] != k || rings < 0) {
        solved.push_back(x);
        face_mark_[x.idx()] = in_solve;
      }
    }
    // The rings of k's faces around the joiners, by vertex adjacency.
    for (int ring = 0, begin = 0; ring < rings; ++ring) {
      const auto end = static_cast<int>(solved.size());
      for (int i = begin; i < end; ++i)
        for (Vertex v : mesh_.vertices(solved[static_cast<std::size_t>(i)]))
          mesh_.for_each_outgoing(v, [&](Halfedge h) {
            const Face g = mesh_.face(h);
            if (g.is_valid() && face_mark_[g.idx()] != in_solve &&
                face_stamp_[g.idx()] == region_ && side_[g.idx()] == k) {
              face_mark_[g.idx()] = in_solve;
              solved.push_back(g);
            }
          });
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
  void pin_two(const std::vector<Face>& faces) {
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
  bool solve_conformal(const std::vector<Face>& faces, const std::vector<Vertex>& free) {
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> entries;
    const auto rows = static_cast<Eigen::Index>(2 * faces.size());
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(rows);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const Uv3 local = flatten_alone(cache_.points(faces[i]));
      const Eigen::Vector2d e1 = local[1] - local[0], e2 = local[2] - local[0];
      const double twice_area = e1.x() * e2.y() - e1.y() * e2.x();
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
        const auto cu = static_cast<Eigen::Index>(2 * fi), cv = cu + 1;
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

  // Side k's new flattening: around the joiners first, the whole cluster when that flips.
  bool flatten(const std::vector<Face>& faces, Index k, std::vector<Face>& solved,
               std::vector<Uv3>& out) {
    for (int rings : {2, -1}) {
      solved.clear();
      if (flatten_side(faces, k, rings, solved, out)) return true;
    }
    return false;
  }

  // Gives every face of the two clusters the side of the new path it lies on: the cluster of
  // the outer border its piece reaches. Returns the faces moved; 0 when the result is refused.
  std::size_t relabel(const Chain& chain, Move& move) {
    const std::vector<Face> faces = region(chain);
    region_ = stamp_;
    for (Face f : faces) side_[f.idx()] = kInvalidIndex;
    for (Face seed : faces) {
      if (side_[seed.idx()] != kInvalidIndex) continue;
      // One piece of the region cut along the path; every face on the outer border votes.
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
      if (conflict || vote == kNone) return 0;
      for (Face f : piece) side_[f.idx()] = vote;
    }
    std::size_t moved = 0;
    for (Face f : faces) {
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
    if (moved == 0 || euler(faces, chain.a) != 1 || euler(faces, chain.b) != 1) return 0;
    if (!flatten(faces, chain.a, move.to_a, move.uv_a) ||
        !flatten(faces, chain.b, move.to_b, move.uv_b))
      return 0;
    return moved;
  }

  static constexpr Index kNone = kInvalidIndex - 1;

  const MeshCache& cache_;
  const Mesh& mesh_;
  const std::vector<Index>& cluster_;
  const std::vector<Uv3>& uv_;
  double max_distortion_;
  std::vector<double> dist_;
  std::vector<Index> via_;  // per vertex, the half-edge Dijkstra reached it by
  std::vector<std::uint64_t> vertex_stamp_;
  std::vector<Eigen::Vector2d> vertex_uv_;
  std::vector<std::uint8_t> on_path_;
  std::vector<Index> side_;
  std::vector<std::uint64_t> face_stamp_;
  std::vector<Index> free_index_;         // per vertex, its unknown in the conformal solve
  std::vector<std::uint64_t> face_mark_;  // the stamp of the faces in the current solve
  std::uint64_t stamp_ = 0;
  std::uint64_t region_ = 0;  // the stamp of the current region's faces
};

std::vector<Chain> Straightener::find_chains() const {
  std::vector<Chain> chains;
  std::vector<std::uint8_t> seen(mesh_.num_edges(), 0);
  for (Edge e : mesh_.edges()) {
    if (seen[e.idx()] != 0 || !is_border(e)) continue;
    Chain chain;
    const Halfedge h = mesh_.halfedge(e, 0);
    chain.a = cluster_across(h);
    chain.b = cluster_across(mesh_.opposite(h));
    std::vector<Edge> half[2];
    Vertex end[2];
    for (int dir = 0; dir < 2; ++dir) {
      Vertex v = dir == 0 ? mesh_.to_vertex(h) : mesh_.from_vertex(h);
      Edge at = e;
      while (!is_junction(v)) {
        const Edge next = next_border(v, at);
        if (!next.is_valid() || next == e) {
          chain.closed = true;
          break;
        }
        half[dir].push_back(next);
        at = next;
        const Halfedge nh = mesh_.halfedge(next, 0);
        v = mesh_.from_vertex(nh) == v ? mesh_.to_vertex(nh) : mesh_.from_vertex(nh);
      }
      end[dir] = v;
      if (chain.closed) break;
    }
    chain.edges.assign(half[1].rbegin(), half[1].rend());
    chain.edges.push_back(e);
    chain.edges.insert(chain.edges.end(), half[0].begin(), half[0].end());
    for (Edge x : chain.edges) seen[x.idx()] = 1;
    chain.s = end[1];
    chain.t = end[0];
    if (chain.s == chain.t) chain.closed = true;
    chains.push_back(std::move(chain));
  }
  return chains;
}

void Straightener::straighten(const Chain& chain, Move& move) {
  move = Move{};
  for (Edge e : chain.edges)
    if (!is_border(e) || !in_pair(cluster_across(mesh_.halfedge(e, 0)), chain) ||
        !in_pair(cluster_across(mesh_.halfedge(e, 1)), chain))
      return;
  if (!is_junction(chain.s) || !is_junction(chain.t)) return;
  double old_length = 0.0;
  for (Edge e : chain.edges) old_length += mesh::edge_length(mesh_, e);
  std::vector<Edge> path;
  const double length = shortest_path(chain, path);
  if (!(length < old_length * (1.0 - 1e-9))) return;
  for (Edge e : path) on_path_[e.idx()] = 1;
  move.moved = relabel(chain, move);
  for (Edge e : path) on_path_[e.idx()] = 0;
}

}  // namespace

StraightenResult straighten_borders(const MeshCache& cache, std::vector<Index>& face_cluster,
                                    std::vector<Uv3>& uv, const std::vector<std::uint8_t>& seam,
                                    std::vector<std::uint8_t>& by_criteria, double max_distortion) {
  const Mesh& mesh = cache.mesh;
  tbb::enumerable_thread_specific<Straightener> workers(
      [&] { return Straightener(cache, face_cluster, uv, max_distortion); });
  std::vector<Chain> chains = workers.local().find_chains();
  const auto clusters =
      static_cast<std::size_t>(1 + *std::max_element(face_cluster.begin(), face_cluster.end()));
  std::vector<std::uint8_t> seamed(clusters, 0);
  for (Edge e : mesh.edges()) {
    const Face f = mesh.face(mesh.halfedge(e, 0));
    if (seam[e.idx()] != 0 && f.is_valid()) seamed[face_cluster[f.idx()]] = 1;
  }
  std::map<std::pair<Index, Index>, int> per_pair;
  for (const Chain& c : chains) ++per_pair[std::minmax(c.a, c.b)];
  // Two disks glued along one arc make a disk, which the new path cuts in two again; along two
  // arcs they make an annulus, where a path between the ends of one arc may not.
  std::erase_if(chains, [&](const Chain& c) {
    return c.closed || per_pair[std::minmax(c.a, c.b)] != 1 || seamed[c.a] != 0 || seamed[c.b] != 0;
  });

  // In waves of borders whose pairs share no cluster, each border after every earlier one of
  // its clusters: the same result as one border after the other, on any number of threads.
  StraightenResult result;
  std::vector<std::uint8_t> done(chains.size(), 0), busy(clusters, 0);
  std::vector<std::size_t> wave;
  std::vector<Move> moves;
  for (std::size_t left = chains.size(); left > 0;) {
    wave.clear();
    std::fill(busy.begin(), busy.end(), 0);
    for (std::size_t i = 0; i < chains.size(); ++i) {
      if (done[i] != 0) continue;
      const Index a = chains[i].a, b = chains[i].b;
      if (busy[a] == 0 && busy[b] == 0) wave.push_back(i);
      busy[a] = busy[b] = 1;  // a later border of a or b waits for this one
    }
    moves.assign(wave.size(), Move{});
    tbb::parallel_for(std::size_t{0}, wave.size(), [&](std::size_t w) {
      workers.local().straighten(chains[wave[w]], moves[w]);
    });
    for (std::size_t w = 0; w < wave.size(); ++w) {
      const Chain& chain = chains[wave[w]];
      const Move& m = moves[w];
      done[wave[w]] = 1;
      --left;
      if (m.moved == 0) continue;
      const auto commit = [&](const std::vector<Face>& to, const std::vector<Uv3>& u, Index k) {
        for (std::size_t i = 0; i < to.size(); ++i) {
          uv[to[i].idx()] = u[i];
          face_cluster[to[i].idx()] = k;
          by_criteria[to[i].idx()] = 0;
        }
      };
      commit(m.to_a, m.uv_a, chain.a);
      commit(m.to_b, m.uv_b, chain.b);
      ++result.borders;
      result.faces += m.moved;
    }
  }
  return result;
}

}  // namespace rectatlas::cluster::detail
