#include "chart/split_chart.h"

#include <rectatlas/geometry.h>

#include <deque>
#include <limits>

#include "chart/cut_surface.h"

namespace rectatlas::chart::detail {
namespace {

constexpr Index kFar = std::numeric_limits<Index>::max();

// Face steps from the sources across chart k's glued edges (multi-source BFS); label[f] is the
// index of the nearest source, ties to the lower one (sources are queued in order).
void grow(const Mesh& mesh, const cluster::Clustering& c, Index k, const std::vector<Face>& sources,
          std::vector<Index>& distance, std::vector<Index>& label) {
  std::deque<Face> queue;
  for (Index s = 0; s < sources.size(); ++s) {
    distance[sources[s].idx()] = 0;
    label[sources[s].idx()] = s;
    queue.push_back(sources[s]);
  }
  while (!queue.empty()) {
    const Face f = queue.front();
    queue.pop_front();
    for (Halfedge h : mesh.halfedges(f)) {
      const Face g = mesh.face(mesh.opposite(h));
      if (!g.is_valid() || c.face_cluster[g.idx()] != k || !glued(mesh, c, mesh.edge(h))) continue;
      if (distance[g.idx()] != kFar) continue;
      distance[g.idx()] = distance[f.idx()] + 1;
      label[g.idx()] = label[f.idx()];
      queue.push_back(g);
    }
  }
}

}  // namespace

bool split_chart(const Mesh& mesh, cluster::Clustering& c, Index k, Face seed) {
  const auto& faces = c.clusters[k].faces;
  if (faces.size() < 2 || c.face_cluster[seed.idx()] != k) return false;
  std::vector<Index> distance(mesh.num_faces(), kFar), label(mesh.num_faces(), kFar);
  grow(mesh, c, k, {seed}, distance, label);
  Face far = seed;
  for (Face f : faces)
    if (distance[f.idx()] != kFar && distance[f.idx()] > distance[far.idx()]) far = f;
  if (far == seed) return false;
  for (Face f : faces) distance[f.idx()] = kFar;
  grow(mesh, c, k, {far, seed}, distance, label);

  cluster::Clustering split = c;
  const auto id = static_cast<Index>(split.clusters.size());
  split.clusters.push_back(c.clusters[k]);
  split.clusters[k].faces.clear();
  split.clusters[id].faces.clear();
  for (Face f : faces) {
    const Index part = label[f.idx()] == 1 ? id : k;
    split.face_cluster[f.idx()] = part;
    split.clusters[part].faces.push_back(f);
  }
  if (split.clusters[k].faces.empty() || split.clusters[id].faces.empty()) return false;
  // A seam between the two parts is a border now.
  for (Face f : split.clusters[id].faces)
    for (Halfedge h : mesh.halfedges(f)) {
      const Face g = mesh.face(mesh.opposite(h));
      if (g.is_valid() && split.face_cluster[g.idx()] == k) split.edge_seam[mesh.edge(h).idx()] = 0;
    }
  // Area and extent of each part (in the parent's frame, which its flattening keeps): the
  // texel balancing and the corner placement read them.
  for (Index part : {k, id}) {
    double area = 0.0;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (Face f : split.clusters[part].faces) {
      area += mesh::face_area(mesh, f);
      for (const Eigen::Vector2d& u : split.corner_uv[f.idx()]) {
        lo = lo.cwiseMin(u);
        hi = hi.cwiseMax(u);
      }
    }
    split.clusters[part].area = area;
    split.clusters[part].extent = hi - lo;
  }
  if (!cluster::check_clustering(mesh, split).empty()) return false;
  c = std::move(split);
  return true;
}

}  // namespace rectatlas::chart::detail
