#include "chart/cut_surface.h"

#include <rectatlas/mesh/parallel.h>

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
  mesh::parallel_for_chunks(
      Index{0}, static_cast<Index>(mesh.num_vertices()), 2048, [&](Index begin, Index end) {
        // Per fan entry i (outgoing half-edge fan[i], counter-clockwise): its corner 3f + k, or
        // invalid at a boundary gap, and whether edge(fan[i]) glues its face to the one before
        // (the face of opposite(fan[i]) is that of fan[i - 1]: ccw_rotated is opposite ∘ prev).
        std::vector<Index> corner;
        std::vector<char> joined;
        for (Index vi = begin; vi != end; ++vi) {
          const Vertex v(vi);
          corner.clear();
          joined.clear();
          Index previous_chart = kInvalidIndex;
          mesh.for_each_outgoing(v, [&](Halfedge h) {
            const Face f = mesh.face(h);
            if (!f.is_valid()) {
              corner.push_back(kInvalidIndex);
              joined.push_back(0);
              previous_chart = kInvalidIndex;
              return;
            }
            // v is the tail of h, so its index in vertices(f) follows from h's place in f.
            const Halfedge first = mesh.halfedge(f);
            const Index k = h == first ? 0 : h == mesh.next(first) ? 1 : 2;
            corner.push_back(3 * f.idx() + k);
            const Index chart = c.face_cluster[f.idx()];
            joined.push_back(chart == previous_chart && c.edge_seam[mesh.edge(h).idx()] == 0);
            previous_chart = chart;
          });
          const std::size_t n = corner.size();
          if (n == 0) continue;
          // The first entry's edge joins it to the last face of the fan.
          joined[0] = glued(mesh, c, mesh.edge(mesh.halfedge(v)));
          // A run starts where the edge is not glued. With every edge glued, the whole fan is one.
          std::size_t s = 0;
          while (s < n && joined[s] != 0) ++s;
          if (s == n) s = 0;
          for (std::size_t i = 0; i < n;) {
            std::size_t j = i;
            Index low = kInvalidIndex;
            do {
              low = std::min(low, corner[(s + j) % n]);
              ++j;
            } while (j < n && joined[(s + j) % n] != 0);
            for (; i < j; ++i) {
              const Index at = corner[(s + i) % n];
              if (at != kInvalidIndex) lowest[at] = low;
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
