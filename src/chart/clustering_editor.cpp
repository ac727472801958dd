#include "chart/clustering_editor.h"

namespace rectatlas::chart::detail {

ClusteringEditor::ClusteringEditor(Mesh& mesh, cluster::Clustering& clustering)
    : mesh_(mesh),
      clustering_(clustering),
      faces_at_start_(mesh.num_faces()),
      chart_(mesh.add_face_attribute<Index>(kInvalidIndex)),
      by_criteria_(mesh.add_face_attribute<std::uint8_t>(0)),
      corner_uv_(mesh.add_halfedge_attribute<Eigen::Vector2d>(Eigen::Vector2d::Zero())),
      seam_(mesh.add_edge_attribute<std::uint8_t>(0)) {
  for (Face f : mesh.faces()) {
    chart_[f] = clustering.face_cluster[f.idx()];
    by_criteria_[f] = clustering.by_criteria[f.idx()];
    const auto hs = mesh.halfedges(f);  // towards corners 1, 2, 0 of vertices(f)
    for (int k = 0; k < 3; ++k) corner_uv_[hs[(k + 2) % 3]] = clustering.corner_uv[f.idx()][k];
  }
  for (Edge e : mesh.edges()) seam_[e] = clustering.edge_seam[e.idx()];
}

ClusteringEditor::Split ClusteringEditor::split_edge(Edge e, double t) {
  const auto first_new_edge = static_cast<Index>(mesh_.num_edges());
  const Vertex m = mesh_.split_edge(e, t);
  // Mesh::split_edge creates the tail m → b as its first new edge.
  return {m, mesh_.halfedge(Edge(first_new_edge), 0)};
}

void ClusteringEditor::commit() {
  cluster::Clustering& c = clustering_;
  c.face_cluster.resize(mesh_.num_faces());
  c.by_criteria.resize(mesh_.num_faces());
  c.corner_uv.resize(mesh_.num_faces());
  c.edge_seam.resize(mesh_.num_edges());
  // Splits may change which half-edge a face starts at, so every face is read back.
  for (Face f : mesh_.faces()) {
    c.face_cluster[f.idx()] = chart_[f];
    c.by_criteria[f.idx()] = by_criteria_[f];
    const auto hs = mesh_.halfedges(f);
    for (int k = 0; k < 3; ++k) c.corner_uv[f.idx()][k] = corner_uv_[hs[(k + 2) % 3]];
  }
  for (Edge e : mesh_.edges()) c.edge_seam[e.idx()] = seam_[e];
  for (std::size_t f = faces_at_start_; f < mesh_.num_faces(); ++f)
    c.clusters[c.face_cluster[f]].faces.push_back(Face(static_cast<Index>(f)));
  faces_at_start_ = mesh_.num_faces();
}

}  // namespace rectatlas::chart::detail
