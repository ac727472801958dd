#pragma once
// The cut surface of a chart set: every chart cut along its seams and apart from its neighbours.
// A *node* is a vertex of the cut surface: the face corners (3f + k, k indexing vertices(f)) of
// one chart joined across the chart's glued (non-seam) edges. A mesh vertex on a chart border
// becomes one node per chart side it touches, so each chart's node set is a topological disk.

#include <rectatlas/chart/borders.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <vector>

namespace rectatlas::chart::detail {

struct CutSurface {
  std::vector<Index> corner_node;   // per corner 3f + k, its node
  std::vector<Index> node_chart;    // per node, its chart
  std::vector<Vertex> node_vertex;  // per node, its mesh vertex
  // Corners of each node: node_corners[node_start[n] .. node_start[n + 1]).
  std::vector<Index> node_start;
  std::vector<Index> node_corners;

  std::size_t num_nodes() const { return node_chart.size(); }
  Index node(const Mesh& mesh, Face f, Vertex v) const {
    return corner_node[3 * f.idx() + static_cast<Index>(mesh.corner_index(f, v))];
  }
  // The node at the tail of a half-edge walked along a chart's loop (its face is in the chart).
  Index node_leaving(const Mesh& mesh, Halfedge out) const {
    return node(mesh, mesh.face(out), mesh.from_vertex(out));
  }
};

// true when e joins two faces of one chart without a seam.
bool glued(const Mesh& mesh, const cluster::Clustering& clustering, Edge e);

// Nodes numbered in order of their first corner (face order), so deterministic; parallel on the
// calling task arena's threads.
CutSurface build_cut_surface(const Mesh& mesh, const cluster::Clustering& clustering);

}  // namespace rectatlas::chart::detail
