#include <rectatlas/cluster/carry.h>

#include <algorithm>

namespace rectatlas::cluster::detail {

Clustering carry(const Mesh& from, const Clustering& c, const Mesh& to,
                 std::span<const Index> face_to, std::span<const Index> vertex_to) {
  Clustering o;
  const std::size_t nf = from.num_faces();
  o.face_cluster.resize(c.face_cluster.size());
  o.corner_uv.resize(c.corner_uv.size());
  o.by_criteria.resize(c.by_criteria.size());
  for (Index f = 0; f < nf; ++f) {
    const Index g = face_to[f];
    if (!c.face_cluster.empty()) o.face_cluster[g] = c.face_cluster[f];
    if (!c.corner_uv.empty()) o.corner_uv[g] = c.corner_uv[f];
    if (!c.by_criteria.empty()) o.by_criteria[g] = c.by_criteria[f];
  }
  o.edge_seam.assign(c.edge_seam.empty() ? 0 : to.num_edges(), 0);
  if (!c.edge_seam.empty())
    for (Edge e : from.edges())
      if (c.edge_seam[e.idx()] != 0) {
        const Halfedge h = from.halfedge(e, 0);
        const Halfedge g = to.find_halfedge(Vertex(vertex_to[from.from_vertex(h).idx()]),
                                            Vertex(vertex_to[from.to_vertex(h).idx()]));
        o.edge_seam[to.edge(g).idx()] = 1;
      }
  o.clusters = c.clusters;
  for (Cluster& k : o.clusters) {
    for (Face& f : k.faces) f = Face(face_to[f.idx()]);
    std::sort(k.faces.begin(), k.faces.end());
    if (k.frame.centre_face.is_valid())
      k.frame.centre_face = Face(face_to[k.frame.centre_face.idx()]);
  }
  o.stats = c.stats;
  return o;
}

}  // namespace rectatlas::cluster::detail
