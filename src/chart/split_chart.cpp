#include "chart/split_chart.h"

#include <rectatlas/mesh/geometry.h>

#include <deque>
#include <limits>

#include <rectatlas/mesh/union_find.h>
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

// Whether `faces` (part of one chart) form a disk once cut along the chart's seams: connected,
// Euler characteristic 1 (as check_clustering() decides it).
bool part_is_disk(const Mesh& mesh, const cluster::Clustering& c, const std::vector<Face>& faces) {
  std::vector<Index> local(mesh.num_faces(), kFar);
  for (Index i = 0; i < faces.size(); ++i) local[faces[i].idx()] = i;
  const auto in_part = [&](Face g) { return g.is_valid() && local[g.idx()] != kFar; };
  rectatlas::detail::UnionFind face_sets(faces.size()), corners(3 * faces.size());
  long glued_edges = 0;
  for (Index i = 0; i < faces.size(); ++i)
    for (Halfedge h : mesh.halfedges(faces[i])) {
      const Face g = mesh.face(mesh.opposite(h));
      // Each glued edge once, from its lower face.
      if (!in_part(g) || c.edge_seam[mesh.edge(h).idx()] != 0 || g.idx() < faces[i].idx()) continue;
      ++glued_edges;
      face_sets.unite(i, local[g.idx()]);
      for (Vertex v : {mesh.from_vertex(h), mesh.to_vertex(h)})
        corners.unite(3 * i + static_cast<Index>(mesh.corner_index(faces[i], v)),
                      3 * local[g.idx()] + static_cast<Index>(mesh.corner_index(g, v)));
    }
  long nodes = 0;
  for (Index i = 0; i < faces.size(); ++i) {
    if (face_sets.find(i) != face_sets.find(0)) return false;
    for (Index j = 0; j < 3; ++j) nodes += corners.find(3 * i + j) == 3 * i + j ? 1 : 0;
  }
  const auto f = static_cast<long>(faces.size());
  return nodes - (3 * f - glued_edges) + f == 1;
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

  std::vector<Face> parts[2];
  for (Face f : faces) parts[label[f.idx()] == 1 ? 1 : 0].push_back(f);
  if (parts[0].empty() || parts[1].empty()) return false;
  // Only the two parts change, so only they are checked (check_clustering() on the whole mesh,
  // for each of dragon's 63 splits, cost a second); the flattening is unchanged.
  for (int p = 0; p < 2; ++p)
    if (!part_is_disk(mesh, c, parts[p])) return false;

  const auto id = static_cast<Index>(c.clusters.size());
  // `faces` (the parent's list) is not read from here on: it is emptied, then the vector grows.
  c.clusters[k].faces.clear();
  cluster::Cluster piece = c.clusters[k];  // the parent's frame
  piece.faces = std::move(parts[1]);
  c.clusters[k].faces = std::move(parts[0]);
  c.clusters.push_back(std::move(piece));
  for (Face f : c.clusters[id].faces) c.face_cluster[f.idx()] = id;
  // A seam between the two parts is a border now.
  for (Face f : c.clusters[id].faces)
    for (Halfedge h : mesh.halfedges(f)) {
      const Face g = mesh.face(mesh.opposite(h));
      if (g.is_valid() && c.face_cluster[g.idx()] == k) c.edge_seam[mesh.edge(h).idx()] = 0;
    }
  // Area and extent of each part (in the parent's frame, which its flattening keeps): the
  // texel balancing and the corner placement read them.
  for (Index part : {k, id}) {
    double area = 0.0;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d hi = -lo;
    for (Face f : c.clusters[part].faces) {
      area += mesh::face_area(mesh, f);
      for (const Eigen::Vector2d& u : c.corner_uv[f.idx()]) {
        lo = lo.cwiseMin(u);
        hi = hi.cwiseMax(u);
      }
    }
    c.clusters[part].area = area;
    c.clusters[part].extent = hi - lo;
  }
  return true;
}

}  // namespace rectatlas::chart::detail
