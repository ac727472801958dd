#pragma once
// Phase II works chart by chart, but a mesh's faces come in the order of its file: on dragon,
// three quarters of the edges join faces more than 1000 apart, so every chart's faces, edges and
// attributes are scattered over the whole mesh and its solve waits on the memory. The copy made
// here numbers faces chart by chart (each chart's in their old order), and its edges follow.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <vector>

namespace rectatlas::chart::detail {

struct ChartOrderedMesh {
  Mesh mesh;  // the same vertices (same indices) and triangles, faces renumbered
  cluster::Clustering clustering;  // carried over: per-face and per-edge data follow
  std::vector<Face> source;        // per face, the face of the input it is
};

// \pre clustering is of mesh.
ChartOrderedMesh order_by_chart(const Mesh& mesh, const cluster::Clustering& clustering);

}  // namespace rectatlas::chart::detail
