#include "cluster/territories.h"

#include <algorithm>
#include <numeric>

namespace rectatlas::cluster::detail {

Territories split_territories(const MeshCache& cache, const std::vector<Index>& face_cluster,
                              const std::vector<Face>& centre_faces, int axis) {
  const std::size_t clusters = centre_faces.size();
  // The groups' work follows their face counts.
  std::vector<std::size_t> faces(clusters, 0);
  for (Index c : face_cluster)
    if (c < clusters) ++faces[c];
  std::vector<std::size_t> order(clusters);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto coordinate = [&](std::size_t c) {
    return cache.centroid[centre_faces[c].idx()][axis];
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return coordinate(a) < coordinate(b); });
  const std::size_t total = std::accumulate(faces.begin(), faces.end(), std::size_t{0});
  Territories t;
  t.cluster_group.assign(clusters, 1);
  std::size_t below = 0;
  for (std::size_t c : order) {
    if (2 * below >= total) break;
    t.cluster_group[c] = 0;
    below += faces[c];
  }

  // Breadth-first by face steps from every assigned face at once, in face order.
  const Mesh& mesh = cache.mesh;
  constexpr std::uint8_t kNone = 2;
  t.face_group.assign(face_cluster.size(), kNone);
  std::vector<Index> queue;
  queue.reserve(face_cluster.size());
  for (std::size_t f = 0; f < face_cluster.size(); ++f)
    if (face_cluster[f] < clusters) {
      t.face_group[f] = t.cluster_group[face_cluster[f]];
      queue.push_back(static_cast<Index>(f));
    }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Face f(queue[head]);
    for (Halfedge h : mesh.halfedges(f)) {
      const Face g = mesh.face(mesh.opposite(h));
      if (!g.is_valid() || t.face_group[g.idx()] != kNone) continue;
      t.face_group[g.idx()] = t.face_group[f.idx()];
      queue.push_back(g.idx());
    }
  }
  // Pieces no cluster reaches (another component): group 0 grows nothing there either.
  for (auto& g : t.face_group)
    if (g == kNone) g = 0;
  // A cluster grows in the territory of its centre face, which is one of its own faces unless
  // the cluster lost them all: it is never planted on a face that stands still.
  for (std::size_t c = 0; c < clusters; ++c)
    t.cluster_group[c] = t.face_group[centre_faces[c].idx()];
  return t;
}

}  // namespace rectatlas::cluster::detail
