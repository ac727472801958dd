#include "chart/order_by_chart.h"

#include <rectatlas/cluster/carry.h>
#include <rectatlas/mesh/renumber.h>

namespace rectatlas::chart::detail {

ChartOrderedMesh order_by_chart(const Mesh& mesh, const cluster::Clustering& clustering) {
  const std::size_t nf = mesh.num_faces();
  const std::size_t charts = clustering.clusters.size();
  // A counting sort by chart keeps the old order within each chart.
  std::vector<Index> start(charts + 1, 0), order(nf);
  for (Index f = 0; f < nf; ++f) ++start[clustering.face_cluster[f] + 1];
  for (std::size_t k = 0; k < charts; ++k) start[k + 1] += start[k];
  for (Index f = 0; f < nf; ++f) order[start[clustering.face_cluster[f]]++] = f;

  mesh::detail::Renumbered r = mesh::detail::renumber(mesh, order, false);
  ChartOrderedMesh out;
  out.clustering = cluster::detail::carry(mesh, clustering, r.mesh, r.new_face, r.new_vertex);
  out.mesh = std::move(r.mesh);
  out.source.reserve(nf);
  for (Index f : r.face_source) out.source.push_back(Face(f));
  return out;
}

}  // namespace rectatlas::chart::detail
