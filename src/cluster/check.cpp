#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/geometry2d.h>

#include <fmt/format.h>

#include <numeric>

#include <rectatlas/mesh/union_find.h>

namespace rectatlas::cluster {
namespace {

using rectatlas::detail::UnionFind;

}  // namespace

std::string check_clustering(const Mesh& mesh, const Clustering& c) {
  const std::size_t nf = mesh.num_faces();
  if (c.face_cluster.size() != nf || c.corner_uv.size() != nf ||
      c.edge_seam.size() != mesh.num_edges())
    return "array sizes do not match the mesh";
  std::vector<std::size_t> counted(c.clusters.size(), 0);
  for (Face f : mesh.faces()) {
    const Index k = c.face_cluster[f.idx()];
    if (k >= c.clusters.size()) return fmt::format("face {} is in no cluster", f.idx());
    ++counted[k];
    const auto& u = c.corner_uv[f.idx()];
    const double area2 = mesh::orient2(u[0], u[1], u[2]);
    if (!(area2 > 0.0))
      return fmt::format("face {} is flipped or degenerate in the flattening of cluster {}",
                         f.idx(), k);
  }
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    if (c.clusters[k].faces.size() != counted[k])
      return fmt::format("cluster {} lists {} faces but {} faces name it", k,
                         c.clusters[k].faces.size(), counted[k]);
    if (counted[k] == 0) return fmt::format("cluster {} is empty", k);
  }

  // The cut surface: faces glued across non-seam edges inside one cluster. It must be connected
  // with Euler characteristic 1 per cluster, which for a connected surface with boundary means
  // a disk; glued corners must carry identical coordinates.
  UnionFind corners(3 * nf);
  UnionFind faces(nf);
  std::vector<long> glued(c.clusters.size(), 0);
  for (Edge e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e, 0);
    const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    if (!f.is_valid() || !g.is_valid()) continue;
    const Index k = c.face_cluster[f.idx()];
    if (k != c.face_cluster[g.idx()] || c.edge_seam[e.idx()] != 0) continue;
    ++glued[k];
    faces.unite(f.idx(), g.idx());
    for (Vertex v : {mesh.from_vertex(h), mesh.to_vertex(h)}) {
      const int cf = mesh.corner_index(f, v), cg = mesh.corner_index(g, v);
      if (c.corner_uv[f.idx()][cf] != c.corner_uv[g.idx()][cg])
        return fmt::format("edge {} is glued but vertex {} has two coordinates in cluster {}",
                           e.idx(), v.idx(), k);
      corners.unite(3 * f.idx() + cf, 3 * g.idx() + cg);
    }
  }
  std::vector<long> vertex_classes(c.clusters.size(), 0);
  std::vector<char> seen(3 * nf, 0);
  std::vector<Index> root_face(c.clusters.size(), kInvalidIndex);
  for (Face f : mesh.faces()) {
    const Index k = c.face_cluster[f.idx()];
    const Index r = faces.find(f.idx());
    if (root_face[k] == kInvalidIndex) root_face[k] = r;
    if (root_face[k] != r) return fmt::format("cluster {} falls apart into pieces", k);
    for (Index j = 0; j < 3; ++j) {
      const Index root = corners.find(3 * f.idx() + j);
      if (seen[root] == 0) {
        seen[root] = 1;
        ++vertex_classes[k];
      }
    }
  }
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const auto f = static_cast<long>(c.clusters[k].faces.size());
    const long chi = vertex_classes[k] - (3 * f - glued[k]) + f;
    if (chi != 1)
      return fmt::format(
          "cluster {} is not a disk once cut along its seams (Euler characteristic {})", k, chi);
  }
  return {};
}

}  // namespace rectatlas::cluster
