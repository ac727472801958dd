#include "chart/clustering_editor.h"

namespace rectatlas::chart::detail {

ClusteringEditor::ClusteringEditor(Mesh& mesh, cluster::Clustering& clustering)
    : mesh_(mesh),
      clustering_(clustering),
      faces_at_start_(mesh.num_faces()),
      edges_at_start_(mesh.num_edges()),
      loaded_(mesh.num_faces(), 0),
      chart_(mesh.add_face_attribute<Index>(kInvalidIndex)),
      by_criteria_(mesh.add_face_attribute<std::uint8_t>(0)),
      corner_uv_(mesh.add_halfedge_attribute<Eigen::Vector2d>(Eigen::Vector2d::Zero())),
      seam_(mesh.add_edge_attribute<std::uint8_t>(0)) {}

void ClusteringEditor::load(Face f) {
  if (!f.is_valid()) return;
  if (f.idx() < faces_at_start_) touched_.push_back(f);
  if (f.idx() >= loaded_.size() || loaded_[f.idx()] != 0) return;
  loaded_[f.idx()] = 1;
  chart_[f] = clustering_.face_cluster[f.idx()];
  by_criteria_[f] = clustering_.by_criteria[f.idx()];
  const auto hs = mesh_.halfedges(f);  // towards corners 1, 2, 0 of vertices(f)
  for (int k = 0; k < 3; ++k) corner_uv_[hs[(k + 2) % 3]] = clustering_.corner_uv[f.idx()][k];
}

ClusteringEditor::Split ClusteringEditor::split_edge(Edge e, double t) {
  const Halfedge h = mesh_.halfedge(e, 0);
  load(mesh_.face(h));
  load(mesh_.face(mesh_.opposite(h)));
  // The halves of e keep its seam flag; the edges cutting the faces are no seams.
  if (e.idx() < edges_at_start_) seam_[e] = clustering_.edge_seam[e.idx()];
  const auto first_new_edge = static_cast<Index>(mesh_.num_edges());
  const Vertex m = mesh_.split_edge(e, t);
  // Mesh::split_edge creates the tail m → b as its first new edge.
  return {m, mesh_.halfedge(Edge(first_new_edge), 0)};
}

void ClusteringEditor::reassign(Face f, Index k, const std::array<Eigen::Vector2d, 3>& uv) {
  load(f);
  chart_[f] = k;
  const auto hs = mesh_.halfedges(f);  // towards corners 1, 2, 0 of vertices(f)
  for (int j = 0; j < 3; ++j) corner_uv_[hs[(j + 2) % 3]] = uv[j];
}

void ClusteringEditor::commit() {
  cluster::Clustering& c = clustering_;
  c.face_cluster.resize(mesh_.num_faces());
  c.by_criteria.resize(mesh_.num_faces());
  c.corner_uv.resize(mesh_.num_faces());
  c.edge_seam.resize(mesh_.num_edges());
  // A split may change which half-edge a face starts at, so each split face is read back.
  const auto write = [&](Face f) {
    c.face_cluster[f.idx()] = chart_[f];
    c.by_criteria[f.idx()] = by_criteria_[f];
    const auto hs = mesh_.halfedges(f);
    for (int k = 0; k < 3; ++k) c.corner_uv[f.idx()][k] = corner_uv_[hs[(k + 2) % 3]];
  };
  for (Face f : touched_) write(f);
  touched_.clear();
  for (std::size_t f = faces_at_start_; f < mesh_.num_faces(); ++f) {
    write(Face(static_cast<Index>(f)));
    c.clusters[c.face_cluster[f]].faces.push_back(Face(static_cast<Index>(f)));
  }
  for (std::size_t e = edges_at_start_; e < mesh_.num_edges(); ++e)
    c.edge_seam[e] = seam_[Edge(static_cast<Index>(e))];
  // The new faces' values are in the attributes already.
  loaded_.resize(mesh_.num_faces(), 1);
  faces_at_start_ = mesh_.num_faces();
  edges_at_start_ = mesh_.num_edges();
}

}  // namespace rectatlas::chart::detail
