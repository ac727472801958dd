#include "chart/cut_surface.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace rectatlas::chart::detail {

bool glued(const Mesh& mesh, const cluster::Clustering& c, Edge e) {
  const Halfedge h = mesh.halfedge(e, 0);
  const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
  return f.is_valid() && g.is_valid() && c.face_cluster[f.idx()] == c.face_cluster[g.idx()] &&
         c.edge_seam[e.idx()] == 0;
}

CutSurface build_cut_surface(const Mesh& mesh, const cluster::Clustering& c) {
  const std::size_t corners = 3 * mesh.num_faces();
  // Per corner, the lowest corner of its node. A node is a run of faces around one vertex
  // joined across glued edges, so each vertex's fan is walked on its own (in parallel); a union
  // over the glued edges of the whole mesh was 5% of dragon's run time, built once a round.
  std::vector<Index> lowest(corners, kInvalidIndex);
  tbb::parallel_for(
      tbb::blocked_range<Index>(0, static_cast<Index>(mesh.num_vertices()), 2048),
      [&](const tbb::blocked_range<Index>& range) {
        std::vector<Halfedge> fan;
        for (Index vi = range.begin(); vi != range.end(); ++vi) {
          const Vertex v(vi);
          fan.clear();
          mesh.for_each_outgoing(v, [&](Halfedge h) { fan.push_back(h); });
          const std::size_t n = fan.size();
          // face(fan[i - 1]) and face(fan[i]) meet across edge(fan[i]); a run starts where it is
          // not glued. With every edge glued, the whole fan is one run.
          std::size_t s = 0;
          while (s < n && glued(mesh, c, mesh.edge(fan[s]))) ++s;
          if (s == n) s = 0;
          for (std::size_t i = 0; i < n;) {
            std::size_t j = i;
            Index low = kInvalidIndex;
            do {
              const Face f = mesh.face(fan[(s + j) % n]);
              if (f.is_valid())
                low = std::min(low, 3 * f.idx() + static_cast<Index>(mesh.corner_index(f, v)));
              ++j;
            } while (j < n && glued(mesh, c, mesh.edge(fan[(s + j) % n])));
            for (; i < j; ++i) {
              const Face f = mesh.face(fan[(s + i) % n]);
              if (f.is_valid())
                lowest[3 * f.idx() + static_cast<Index>(mesh.corner_index(f, v))] = low;
            }
          }
        }
      });
  CutSurface s;
  s.corner_node.assign(corners, kInvalidIndex);
  std::vector<Index> root_node(corners, kInvalidIndex);
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    for (Index k = 0; k < 3; ++k) {
      const Index corner = 3 * f.idx() + k;
      const Index root = lowest[corner];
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
