#include "cluster/smooth_borders.h"

#include <deque>
#include <optional>

namespace rectatlas::cluster::detail {
namespace {

class Smoother {
 public:
  explicit Smoother(const ClusterState& state)
      : cache_(state.cache),
        mesh_(state.mesh()),
        cluster_(state.face_cluster),
        uv_(state.uv),
        seam_(state.seam),
        by_criteria_(state.by_criteria),
        moved_(mesh_.num_faces(), 0) {
    for (Index c : cluster_)
      if (c != kInvalidIndex) {
        if (size_.size() <= c) size_.resize(c + 1, 0);
        ++size_[c];
      }
  }

  std::size_t straighten() {
    std::deque<Index> queue;
    std::vector<std::uint8_t> queued(mesh_.num_faces(), 1);
    for (Face f : mesh_.faces()) queue.push_back(f.idx());
    std::size_t moves = 0;
    while (!queue.empty()) {
      const Face f(queue.front());
      queue.pop_front();
      queued[f.idx()] = 0;
      const Index c = cluster_[f.idx()];
      if (c == kInvalidIndex) continue;
      const Index target = two_edge_neighbour(f);
      if (target == kInvalidIndex || !move(f, target)) continue;
      ++moves;
      // The faces around the moved one may stick out now.
      for (Vertex v : mesh_.vertices(f))
        mesh_.for_each_outgoing(v, [&](Halfedge h) {
          const Face g = mesh_.face(h);
          if (g.is_valid() && queued[g.idx()] == 0) {
            queued[g.idx()] = 1;
            queue.push_back(g.idx());
          }
        });
    }
    return moves;
  }

 private:
  // The other cluster f meets across exactly two of its non-crease edges, if any.
  Index two_edge_neighbour(Face f) const {
    Index across[3];
    int k = 0;
    for (Halfedge h : mesh_.halfedges(f)) {
      const Face g = mesh_.face(mesh_.opposite(h));
      across[k++] = g.is_valid() && cache_.feature[mesh_.edge(h).idx()] == 0 ? cluster_[g.idx()]
                                                                             : kInvalidIndex;
    }
    const Index c = cluster_[f.idx()];
    for (int j = 0; j < 3; ++j)
      if (across[j] != c && across[j] != kInvalidIndex && across[j] == across[(j + 1) % 3] &&
          across[j] != across[(j + 2) % 3])
        return across[j];
    return kInvalidIndex;
  }

  // Whether v's faces, other than f, are all in cluster k with no seam among them.
  bool surrounded(Vertex v, Face f, Index k) const {
    bool ok = true;
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      const Face g = mesh_.face(h);
      if (!g.is_valid() || (g != f && cluster_[g.idx()] != k) || seam_[mesh_.edge(h).idx()] != 0)
        ok = false;
    });
    return ok;
  }

  // Whether cluster k stays a disk when f leaves or joins it: f meets k along one edge (an ear,
  // whose tip must belong to f alone) or two (a notch around a vertex inner to k with f).
  bool stays_disk(Face f, Index k, const Index nb[3]) const {
    int n = 0, apex = 0;
    // Edge j runs from corner j to j + 1, opposite corner j + 2: the apex is the corner opposite
    // the one edge into k, or opposite the one edge not into k.
    for (int j = 0; j < 3; ++j) n += nb[j] == k ? 1 : 0;
    for (int j = 0; j < 3; ++j)
      if ((nb[j] == k) == (n == 1)) apex = (j + 2) % 3;
    if (n != 1 && n != 2) return false;
    const Vertex v = mesh_.vertices(f)[static_cast<std::size_t>(apex)];
    return n == 1 ? !touches(mesh_, cluster_, k, f, v) : surrounded(v, f, k);
  }

  // f's flattening continued from cluster d's across their shared edges (§4.2 cases 1 and 2);
  // empty when it would be flipped or degenerate.
  std::optional<Uv3> flattening(Face f, Index d, const Index nb[3]) const {
    const auto hs = mesh_.halfedges(f);
    const auto vs = mesh_.vertices(f);
    const auto p = cache_.points(f);
    Uv3 u;
    unsigned known = 0;
    for (int k = 0; k < 3; ++k) {
      if (nb[k] != d) continue;
      const Face g = mesh_.face(mesh_.opposite(hs[k]));
      for (int j : {k, (k + 1) % 3}) {
        u[j] = uv_[g.idx()][mesh_.corner_index(g, vs[j])];
        known |= 1U << j;
      }
    }
    if (known != 7U) {
      const int j = known == 3U ? 2 : known == 6U ? 0 : 1;
      u[j] = unfold(u[(j + 1) % 3], u[(j + 2) % 3], p[(j + 1) % 3], p[(j + 2) % 3], p[j]);
    }
    if (!std::isfinite(distortion(p, u))) return std::nullopt;
    return u;
  }

  bool move(Face f, Index d) {
    const Index c = cluster_[f.idx()];
    if (size_[c] < 2 || moved_[f.idx()] != 0) return false;
    const auto hs = mesh_.halfedges(f);
    Index nb[3];
    for (int k = 0; k < 3; ++k) {
      const Edge e = mesh_.edge(hs[k]);
      if (seam_[e.idx()] != 0) return false;
      const Face g = mesh_.face(mesh_.opposite(hs[k]));
      nb[k] = g.is_valid() ? cluster_[g.idx()] : kInvalidIndex;
      // Growth never glues across a crease; neither does this.
      if (nb[k] == d && cache_.feature[e.idx()] != 0) return false;
    }
    if (!stays_disk(f, c, nb) || !stays_disk(f, d, nb)) return false;
    const std::optional<Uv3> u = flattening(f, d, nb);
    if (!u) return false;
    --size_[c];
    ++size_[d];
    cluster_[f.idx()] = d;
    uv_[f.idx()] = *u;
    by_criteria_[f.idx()] = 0;
    moved_[f.idx()] = 1;
    return true;
  }

  const MeshCache& cache_;
  const Mesh& mesh_;
  std::vector<Index>& cluster_;
  std::vector<Uv3>& uv_;
  const std::vector<std::uint8_t>& seam_;
  std::vector<std::uint8_t>& by_criteria_;
  std::vector<std::uint8_t> moved_;
  std::vector<std::size_t> size_;
};

}  // namespace

std::size_t smooth_borders(ClusterState state) { return Smoother(state).straighten(); }

}  // namespace rectatlas::cluster::detail
