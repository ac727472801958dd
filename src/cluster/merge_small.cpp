#include "cluster/merge_small.h"

#include <rectatlas/mesh/geometry.h>

#include <algorithm>
#include <map>

#include "cluster/border_editor.h"
#include "cluster/realign.h"

namespace rectatlas::cluster::detail {

std::size_t merge_small_clusters(ClusterState state, double max_distortion, double min_area) {
  const Mesh& mesh = state.mesh();
  const std::vector<Index>& face_cluster = state.face_cluster;
  if (face_cluster.empty()) return 0;
  const std::vector<std::uint8_t> seamed = seamed_clusters(state);
  const std::size_t clusters = seamed.size();
  std::vector<std::vector<Face>> groups = members(face_cluster, clusters);
  std::vector<double> area(clusters, 0.0);
  for (Face f : mesh.faces()) area[face_cluster[f.idx()]] += state.cache.area[f.idx()];
  BorderEditor editor(state, max_distortion);
  std::size_t merged = 0;
  for (std::size_t c = 0; c < clusters; ++c) {
    if (groups[c].empty() || !(area[c] < min_area) || seamed[c] != 0) continue;
    const auto small = static_cast<Index>(c);
    // Its neighbours by the length of border they share, longest first.
    std::map<Index, double> shared;
    for (Face f : groups[c])
      for (Halfedge h : mesh.halfedges(f)) {
        const Face g = mesh.face(mesh.opposite(h));
        if (g.is_valid() && face_cluster[g.idx()] != small)
          shared[face_cluster[g.idx()]] += mesh::edge_length(mesh, mesh.edge(h));
      }
    std::vector<std::pair<double, Index>> order;
    for (const auto& [k, length] : shared)
      if (seamed[k] == 0) order.emplace_back(-length, k);
    std::sort(order.begin(), order.end());
    for (const auto& [minus_length, into] : order) {
      editor.select(ClusterGroup{into, small}, groups[c].front());
      if (editor.merge(small, into) == 0) continue;
      Redrawn r;
      if (!editor.flatten(r)) continue;
      commit(r, editor.group(), state);
      groups[into].insert(groups[into].end(), groups[c].begin(), groups[c].end());
      groups[c].clear();
      area[into] += area[c];
      area[c] = 0.0;
      ++merged;
      break;
    }
  }
  return merged;
}

}  // namespace rectatlas::cluster::detail
