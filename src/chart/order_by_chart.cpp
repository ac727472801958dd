#include "chart/order_by_chart.h"

#include <algorithm>

namespace rectatlas::chart::detail {

ChartOrderedMesh order_by_chart(const Mesh& mesh, const cluster::Clustering& clustering) {
  const std::size_t nf = mesh.num_faces();
  const std::size_t charts = clustering.clusters.size();
  // A counting sort by chart keeps the old order within each chart.
  std::vector<Index> start(charts + 1, 0), new_face(nf);
  for (Index f = 0; f < nf; ++f) ++start[clustering.face_cluster[f] + 1];
  for (std::size_t k = 0; k < charts; ++k) start[k + 1] += start[k];
  for (Index f = 0; f < nf; ++f) new_face[f] = start[clustering.face_cluster[f]]++;

  ChartOrderedMesh out;
  out.source.resize(nf);
  std::vector<std::array<Index, 3>> triangles(nf);
  for (Face f : mesh.faces()) {
    const Index g = new_face[f.idx()];
    out.source[g] = f;
    const auto vs = mesh.vertices(f);
    triangles[g] = {vs[0].idx(), vs[1].idx(), vs[2].idx()};
  }
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(mesh.num_vertices());
  for (Vertex v : mesh.vertices()) positions.push_back(mesh.position(v));
  out.mesh = Mesh::from_triangles(std::move(positions), triangles);

  const cluster::Clustering& c = clustering;
  cluster::Clustering& o = out.clustering;
  o.face_cluster.resize(nf);
  o.corner_uv.resize(c.corner_uv.size());
  o.by_criteria.resize(c.by_criteria.size());
  for (Index g = 0; g < nf; ++g) {
    const Index f = out.source[g].idx();
    o.face_cluster[g] = c.face_cluster[f];
    if (!c.corner_uv.empty()) o.corner_uv[g] = c.corner_uv[f];
    if (!c.by_criteria.empty()) o.by_criteria[g] = c.by_criteria[f];
  }
  o.edge_seam.assign(out.mesh.num_edges(), 0);
  if (!c.edge_seam.empty())
    for (Edge e : mesh.edges())
      if (c.edge_seam[e.idx()] != 0) {
        const Halfedge h = mesh.halfedge(e, 0);
        const Halfedge g = out.mesh.find_halfedge(mesh.from_vertex(h), mesh.to_vertex(h));
        o.edge_seam[out.mesh.edge(g).idx()] = 1;
      }
  o.clusters = c.clusters;
  for (cluster::Cluster& k : o.clusters) {
    for (Face& f : k.faces) f = Face(new_face[f.idx()]);
    std::sort(k.faces.begin(), k.faces.end());
    if (k.frame.centre_face.is_valid())
      k.frame.centre_face = Face(new_face[k.frame.centre_face.idx()]);
  }
  o.stats = c.stats;
  return out;
}

}  // namespace rectatlas::chart::detail
