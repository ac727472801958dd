#include "cluster/straighten_borders.h"

#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/parallel.h>

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <map>

#include "cluster/border_editor.h"

namespace rectatlas::cluster::detail {
namespace {

struct Chain {
  Index a = kInvalidIndex, b = kInvalidIndex;  // the clusters on either side
  Vertex s, t;                                 // its ends
  std::vector<Edge> edges;
  bool closed = false;
};

// Finds the borders and straightens them one at a time, reading the clusters without changing
// them (see BorderEditor).
class Straightener {
 public:
  Straightener(const ClusterState& state, double max_distortion)
      : editor_(state, max_distortion), mesh_(state.mesh()) {}

  //! The borders between two clusters, junction to junction, in the order of their first edge.
  std::vector<Chain> find_chains() const;
  //! The straightened border of `chain` into `move` (move.moved = 0 when it stays).
  void straighten(const Chain& chain, Redrawn& move);

 private:
  BorderEditor editor_;
  const Mesh& mesh_;
};

std::vector<Chain> Straightener::find_chains() const {
  const BorderEditor& ed = editor_;
  std::vector<Chain> chains;
  std::vector<std::uint8_t> seen(mesh_.num_edges(), 0);
  for (Edge e : mesh_.edges()) {
    if (seen[e.idx()] != 0 || !ed.is_border(e)) continue;
    Chain chain;
    const Halfedge h = mesh_.halfedge(e, 0);
    chain.a = ed.cluster_across(h);
    chain.b = ed.cluster_across(mesh_.opposite(h));
    std::vector<Edge> half[2];
    Vertex end[2];
    for (int dir = 0; dir < 2; ++dir) {
      end[dir] = ed.follow(dir == 0 ? mesh_.to_vertex(h) : mesh_.from_vertex(h), e, &half[dir],
                           chain.closed);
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

void Straightener::straighten(const Chain& chain, Redrawn& move) {
  move = Redrawn{};
  const ClusterGroup pair{chain.a, chain.b};
  for (Edge e : chain.edges)
    if (!editor_.is_border(e) || !pair.has(editor_.cluster_across(mesh_.halfedge(e, 0))) ||
        !pair.has(editor_.cluster_across(mesh_.halfedge(e, 1))))
      return;
  if (!editor_.is_junction(chain.s) || !editor_.is_junction(chain.t)) return;
  double old_length = 0.0;
  for (Edge e : chain.edges) old_length += mesh::edge_length(mesh_, e);
  editor_.select(pair, mesh_.face(mesh_.halfedge(chain.edges.front(), 0)));
  std::vector<Edge> path;
  const double length = editor_.shortest_paths(chain.s, std::span(&chain.t, 1), path);
  if (!(length < old_length * (1.0 - 1e-9))) return;
  move.moved = editor_.label(path);
  if (move.moved > 0 && !editor_.flatten(move)) move.moved = 0;
}

}  // namespace

StraightenResult straighten_borders(ClusterState state, double max_distortion) {
  tbb::enumerable_thread_specific<Straightener> workers(
      [&] { return Straightener(state, max_distortion); });
  std::vector<Chain> chains = workers.local().find_chains();
  const std::vector<std::uint8_t> seamed = seamed_clusters(state);
  const std::size_t clusters = seamed.size();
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
  std::vector<Redrawn> moves;
  for (std::size_t left = chains.size(); left > 0;) {
    wave.clear();
    std::fill(busy.begin(), busy.end(), 0);
    for (std::size_t i = 0; i < chains.size(); ++i) {
      if (done[i] != 0) continue;
      const Index a = chains[i].a, b = chains[i].b;
      if (busy[a] == 0 && busy[b] == 0) wave.push_back(i);
      busy[a] = busy[b] = 1;  // a later border of a or b waits for this one
    }
    moves.assign(wave.size(), Redrawn{});
    mesh::parallel_for(wave.size(), 1, [&](std::size_t w) {
      workers.local().straighten(chains[wave[w]], moves[w]);
    });
    for (std::size_t w = 0; w < wave.size(); ++w) {
      const Chain& chain = chains[wave[w]];
      const Redrawn& m = moves[w];
      done[wave[w]] = 1;
      --left;
      if (m.moved == 0) continue;
      commit(m, ClusterGroup{chain.a, chain.b}, state);
      ++result.borders;
      result.faces += m.moved;
    }
  }
  return result;
}

}  // namespace rectatlas::cluster::detail
