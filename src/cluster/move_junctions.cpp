#include "cluster/move_junctions.h"

#include <rectatlas/mesh/parallel.h>

#include <tbb/enumerable_thread_specific.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "cluster/border_editor.h"

namespace rectatlas::cluster::detail {
namespace {

// A vertex where three clusters meet, with its three borders: arm i leaves along arms[i],
// between the clusters pairs[i], and ends at the junction ends[i].
struct Junction {
  Vertex at;
  ClusterGroup group;
  std::array<Edge, 3> arms;
  std::array<Vertex, 3> ends;
  std::array<std::array<Index, 2>, 3> pairs;
};

// Candidate places around a junction: kDirections directions at kStep × the side of the
// smallest of its clusters taken as a square (0.24 as well was no better, docs/cluster.md).
constexpr std::size_t kDirections = 8;
constexpr double kStep = 0.12;
// The candidates whose estimated gain is highest are redrawn for real, this many of them.
constexpr std::size_t kRedrawn = 2;
// A move must raise the sum of the three rectangularities by this much.
constexpr double kMinGain = 1e-3;

// The linear map of a cluster's flattening near a vertex, from one of its faces there.
struct LocalMap {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 3> jacobian = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Vector2d operator()(const Eigen::Vector3d& p) const {
    return uv + jacobian * (p - origin);
  }
};

class JunctionMover {
 public:
  JunctionMover(const ClusterState& state, double max_distortion)
      : editor_(state, max_distortion),
        cache_(state.cache),
        mesh_(state.mesh()),
        cluster_(state.face_cluster),
        uv_(state.uv),
        redrawn_stamp_(mesh_.num_faces(), 0),
        redrawn_uv_(mesh_.num_faces()) {}

  //! The three clusters around v when exactly three meet there, inside the mesh.
  std::optional<ClusterGroup> clusters_at(Vertex v) const {
    ClusterGroup g;
    int count = 0;
    bool ok = true;
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      const Index c = editor_.cluster_across(h);
      if (c == kInvalidIndex || (count == 3 && !g.has(c))) {
        ok = false;
      } else if (!g.has(c)) {
        (count == 0 ? g.a : count == 1 ? g.b : g.c) = c;
        ++count;
      }
    });
    if (!ok || count != 3) return std::nullopt;
    return g;
  }

  //! v as a junction that may move: three clusters, none seamed, three borders to three other
  //! junctions, no crease at v.
  std::optional<Junction> find(Vertex v, const std::vector<std::uint8_t>& seamed) const;
  //! The best move of j into `best`, and its gain (0 when none is worth it).
  double move(const Junction& j, Redrawn& best);

 private:
  // The junction at the other end of the border from j along e; invalid when it comes back.
  Vertex trace(Vertex j, Edge e) const {
    bool closed = false;
    const Vertex v = editor_.follow(editor_.other_end(e, j), e, nullptr, closed);
    return closed || v == j ? Vertex() : v;
  }

  // Cluster k's flattening near v, from a face of k at v; false when k has none there.
  bool local_map(Vertex v, Index k, LocalMap& out) const;
  std::vector<Vertex> candidates(const Junction& j, const std::array<LocalMap, 3>& maps);
  // The sum of the group's rectangularities, with uv_of(f, k) the flattening of its face f in
  // member k; labelled: by the sides of the last label(), else by the clusters as they are.
  template <class UvOf>
  double rectangularity(bool labelled, UvOf uv_of) const {
    const ClusterGroup& g = editor_.group();
    std::array<UvBox, 3> boxes;
    for (Face f : editor_.faces()) {
      const Index k = labelled ? editor_.side(f) : cluster_[f.idx()];
      const int i = k == g.a ? 0 : k == g.b ? 1 : 2;
      boxes[static_cast<std::size_t>(i)].add(uv_of(f, k));
    }
    return boxes[0].rectangularity() + boxes[1].rectangularity() + boxes[2].rectangularity();
  }
  // Redraws the three borders from w along the trees from their far ends; the faces that
  // move, 0 when refused.
  std::size_t redraw(Vertex w) {
    path_.clear();
    for (const PathTree& t : trees_)
      if (!editor_.path_to_root(t, w, path_)) return 0;
    return editor_.label(path_);
  }

  BorderEditor editor_;
  const MeshCache& cache_;
  const Mesh& mesh_;
  const std::vector<Index>& cluster_;
  const std::vector<Uv3>& uv_;
  std::vector<Edge> path_;
  std::array<PathTree, 3> trees_;  // from the far ends of the junction's three borders
  std::vector<std::uint64_t> redrawn_stamp_;
  std::vector<Uv3> redrawn_uv_;
  std::uint64_t stamp_ = 0;
};

std::optional<Junction> JunctionMover::find(Vertex v,
                                            const std::vector<std::uint8_t>& seamed) const {
  const auto group = clusters_at(v);
  if (!group || seamed[group->a] != 0 || seamed[group->b] != 0 || seamed[group->c] != 0)
    return std::nullopt;
  Junction j;
  j.at = v;
  j.group = *group;
  int borders = 0;
  bool crease = false;
  mesh_.for_each_outgoing(v, [&](Halfedge h) {
    const Edge e = mesh_.edge(h);
    crease = crease || cache_.feature[e.idx()] != 0;
    if (!editor_.is_border(e)) return;
    if (borders < 3) {
      j.arms[static_cast<std::size_t>(borders)] = e;
      j.pairs[static_cast<std::size_t>(borders)] = {editor_.cluster_across(h),
                                                    editor_.cluster_across(mesh_.opposite(h))};
    }
    ++borders;
  });
  if (crease || borders != 3) return std::nullopt;
  for (std::size_t i = 0; i < 3; ++i) {
    j.ends[i] = trace(v, j.arms[i]);
    if (!j.ends[i].is_valid()) return std::nullopt;
  }
  if (j.ends[0] == j.ends[1] || j.ends[1] == j.ends[2] || j.ends[0] == j.ends[2])
    return std::nullopt;
  return j;
}

bool JunctionMover::local_map(Vertex v, Index k, LocalMap& out) const {
  bool found = false;
  mesh_.for_each_outgoing(v, [&](Halfedge h) {
    const Face f = mesh_.face(h);
    if (found || !f.is_valid() || cluster_[f.idx()] != k) return;
    const auto p = cache_.points(f);
    const Uv3& u = uv_[f.idx()];
    Eigen::Matrix<double, 3, 2> e;
    e << p[1] - p[0], p[2] - p[0];
    Eigen::Matrix2d d;
    d << u[1] - u[0], u[2] - u[0];
    const Eigen::Matrix2d gram = e.transpose() * e;
    if (!(std::abs(gram.determinant()) > 0.0)) return;
    out.jacobian = d * gram.inverse() * e.transpose();
    const auto i = static_cast<std::size_t>(mesh_.corner_index(f, v));
    out.origin = p[i];
    out.uv = u[i];
    found = true;
  });
  return found;
}

std::vector<Vertex> JunctionMover::candidates(const Junction& j,
                                              const std::array<LocalMap, 3>& maps) {
  std::vector<Vertex> out;
  const auto add = [&](Vertex w) {
    if (w.is_valid() && w != j.at && std::find(out.begin(), out.end(), w) == out.end())
      out.push_back(w);
  };
  // Straight through j for member x: on the chord between the far ends of x's two borders.
  for (int m = 0; m < 3; ++m) {
    const Index x = j.group[m];
    std::array<Eigen::Vector2d, 2> p;
    int n = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      LocalMap end;
      if ((j.pairs[i][0] == x || j.pairs[i][1] == x) && n < 2 && local_map(j.ends[i], x, end))
        p[static_cast<std::size_t>(n++)] = end.uv;
    }
    const Eigen::Vector2d chord = p[1] - p[0];
    if (n != 2 || !(chord.squaredNorm() > 0.0)) continue;
    const Eigen::Vector2d uj = maps[static_cast<std::size_t>(m)].uv;
    const double t = std::clamp((uj - p[0]).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d target = p[0] + t * chord;
    Vertex w;
    double nearest = (uj - target).squaredNorm();
    for (Face f : editor_.faces()) {
      if (cluster_[f.idx()] != x) continue;
      const auto vs = mesh_.vertices(f);
      for (int i = 0; i < 3; ++i) {
        const double d = (uv_[f.idx()][static_cast<std::size_t>(i)] - target).squaredNorm();
        if (d < nearest && editor_.passable(vs[i])) {
          nearest = d;
          w = vs[i];
        }
      }
    }
    add(w);
  }
  // Around j, in its tangent plane, for the moves no chord suggests.
  std::array<double, 3> area = {0.0, 0.0, 0.0};
  for (Face f : editor_.faces()) {
    const Index k = cluster_[f.idx()];
    area[k == j.group.a ? 0 : k == j.group.b ? 1 : 2] += cache_.area[f.idx()];
  }
  const double side = std::sqrt(*std::min_element(area.begin(), area.end()));
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  mesh_.for_each_outgoing(j.at, [&](Halfedge h) {
    if (const Face f = mesh_.face(h); f.is_valid()) {
      const auto q = cache_.points(f);
      normal += (q[1] - q[0]).cross(q[2] - q[0]);
    }
  });
  if (!(normal.squaredNorm() > 0.0)) return out;
  normal.normalize();
  const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
  const Eigen::Vector3d pj = mesh_.position(j.at);
  std::array<Vertex, kDirections> pick;
  std::array<double, kDirections> miss;
  std::array<Eigen::Vector3d, kDirections> spot;
  const double r = kStep * side;
  for (std::size_t s = 0; s < kDirections; ++s) {
    const double angle =
        2.0 * std::numbers::pi * static_cast<double>(s) / static_cast<double>(kDirections);
    spot[s] = pj + r * (std::cos(angle) * t1 + std::sin(angle) * t2);
    miss[s] = 0.5 * r;
  }
  for (Face f : editor_.faces())
    for (Vertex v : mesh_.vertices(f)) {
      if (v == j.at) continue;
      const Eigen::Vector3d& pv = mesh_.position(v);
      for (std::size_t s = 0; s < kDirections; ++s) {
        const double d = (pv - spot[s]).norm();
        if (d < miss[s] && editor_.passable(v)) {
          miss[s] = d;
          pick[s] = v;
        }
      }
    }
  for (Vertex w : pick) add(w);
  return out;
}

double JunctionMover::move(const Junction& j, Redrawn& best) {
  best = Redrawn{};
  editor_.select(j.group, mesh_.face(mesh_.halfedge(j.arms[0], 0)));
  std::array<LocalMap, 3> maps;
  for (int m = 0; m < 3; ++m)
    if (!local_map(j.at, j.group[m], maps[static_cast<std::size_t>(m)])) return 0.0;
  const auto as_is = [&](Face f, Index) -> const Uv3& { return uv_[f.idx()]; };
  const double before = rectangularity(false, as_is);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::array<Vertex, 2> others = {j.ends[(i + 1) % 3], j.ends[(i + 2) % 3]};
    editor_.grow_tree(j.ends[i], others, trees_[i]);
  }
  // Estimated with the faces that change cluster carried by their new cluster's map at j.
  const auto extrapolated = [&](Face f, Index k) {
    if (cluster_[f.idx()] == k) return uv_[f.idx()];
    const LocalMap& map = maps[k == j.group.a ? 0 : k == j.group.b ? 1 : 2];
    const auto p = cache_.points(f);
    return Uv3{map(p[0]), map(p[1]), map(p[2])};
  };
  std::vector<std::pair<double, Vertex>> promising;
  for (Vertex w : candidates(j, maps)) {
    if (redraw(w) == 0) continue;
    const double gain = rectangularity(true, extrapolated) - before;
    if (gain > kMinGain) promising.emplace_back(gain, w);
  }
  std::stable_sort(promising.begin(), promising.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  double best_gain = 0.0;
  for (std::size_t i = 0; i < std::min(kRedrawn, promising.size()); ++i) {
    Redrawn r;
    r.moved = redraw(promising[i].second);
    if (r.moved == 0 || !editor_.flatten(r)) continue;
    ++stamp_;
    for (std::size_t m = 0; m < 3; ++m)
      for (std::size_t k = 0; k < r.faces[m].size(); ++k) {
        redrawn_stamp_[r.faces[m][k].idx()] = stamp_;
        redrawn_uv_[r.faces[m][k].idx()] = r.uv[m][k];
      }
    const double gain = rectangularity(true,
                                       [&](Face f, Index) -> const Uv3& {
                                         return redrawn_stamp_[f.idx()] == stamp_
                                                    ? redrawn_uv_[f.idx()]
                                                    : uv_[f.idx()];
                                       }) -
                        before;
    if (gain > std::max(best_gain, kMinGain)) {
      best_gain = gain;
      best = std::move(r);
    }
  }
  return best_gain;
}

}  // namespace

JunctionResult move_junctions(ClusterState state, double max_distortion) {
  const Mesh& mesh = state.mesh();
  JunctionResult result;
  if (state.face_cluster.empty()) return result;
  tbb::enumerable_thread_specific<JunctionMover> workers(
      [&] { return JunctionMover(state, max_distortion); });
  const std::vector<std::uint8_t> seamed = seamed_clusters(state);
  const std::size_t clusters = seamed.size();
  JunctionMover& first = workers.local();
  std::vector<Vertex> pending;
  for (Vertex v : mesh.vertices())
    if (first.find(v, seamed)) pending.push_back(v);

  // In waves of junctions whose clusters are disjoint, each junction after every earlier one
  // that shares a cluster with it; a wave's moves are found side by side and committed in order.
  std::vector<std::uint8_t> busy(clusters, 0);
  std::vector<Junction> wave;
  std::vector<Redrawn> moves;
  std::vector<double> gains;
  while (!pending.empty()) {
    wave.clear();
    std::fill(busy.begin(), busy.end(), 0);
    std::vector<Vertex> later;
    for (Vertex v : pending) {
      const auto group = first.clusters_at(v);
      if (!group) continue;
      const bool blocked = busy[group->a] != 0 || busy[group->b] != 0 || busy[group->c] != 0;
      busy[group->a] = busy[group->b] = busy[group->c] = 1;
      if (blocked) {
        later.push_back(v);
      } else if (auto j = first.find(v, seamed)) {
        wave.push_back(*j);
      }
    }
    pending = std::move(later);
    moves.assign(wave.size(), Redrawn{});
    gains.assign(wave.size(), 0.0);
    mesh::parallel_for(wave.size(), 1,
                       [&](std::size_t w) { gains[w] = workers.local().move(wave[w], moves[w]); });
    for (std::size_t w = 0; w < wave.size(); ++w) {
      if (!(gains[w] > 0.0) || moves[w].moved == 0) continue;
      commit(moves[w], wave[w].group, state);
      ++result.junctions;
      result.faces += moves[w].moved;
    }
  }
  return result;
}

}  // namespace rectatlas::cluster::detail
