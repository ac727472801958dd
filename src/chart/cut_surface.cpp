#include "chart/cut_surface.h"

#include "mesh/union_find.h"

namespace rectatlas::chart::detail {

bool glued(const Mesh& mesh, const cluster::Clustering& c, Edge e) {
  const Halfedge h = mesh.halfedge(e, 0);
  const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
  return f.is_valid() && g.is_valid() && c.face_cluster[f.idx()] == c.face_cluster[g.idx()] &&
         c.edge_seam[e.idx()] == 0;
}

CutSurface build_cut_surface(const Mesh& mesh, const cluster::Clustering& c) {
  const std::size_t corners = 3 * mesh.num_faces();
  rectatlas::detail::UnionFind uf(corners);
  for (Edge e : mesh.edges()) {
    if (!glued(mesh, c, e)) continue;
    const Halfedge h = mesh.halfedge(e, 0);
    const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    for (Vertex v : {mesh.from_vertex(h), mesh.to_vertex(h)})
      uf.unite(3 * f.idx() + static_cast<Index>(mesh.corner_index(f, v)),
               3 * g.idx() + static_cast<Index>(mesh.corner_index(g, v)));
  }
  CutSurface s;
  s.corner_node.assign(corners, kInvalidIndex);
  std::vector<Index> root_node(corners, kInvalidIndex);
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    for (Index k = 0; k < 3; ++k) {
      const Index corner = 3 * f.idx() + k;
      const Index root = uf.find(corner);
      if (root_node[root] == kInvalidIndex) {
        root_node[root] = static_cast<Index>(s.node_chart.size());
        s.node_chart.push_back(c.face_cluster[f.idx()]);
        s.node_vertex.push_back(vs[k]);
      }
      s.corner_node[corner] = root_node[root];
    }
  }
  s.node_start.assign(s.num_nodes() + 1, 0);
  for (Index n : s.corner_node) ++s.node_start[n + 1];
  for (std::size_t n = 0; n < s.num_nodes(); ++n) s.node_start[n + 1] += s.node_start[n];
  s.node_corners.resize(corners);
  std::vector<Index> fill(s.node_start.begin(), s.node_start.end() - 1);
  for (Index corner = 0; corner < corners; ++corner)
    s.node_corners[fill[s.corner_node[corner]]++] = corner;
  return s;
}

}  // namespace rectatlas::chart::detail
