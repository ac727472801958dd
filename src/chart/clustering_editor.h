#pragma once
// Edits a mesh while its clustering follows: the clustering's values of the faces and edges
// being split are carried as mesh attributes (face → chart, corner coordinates as half-edge
// corner values, seams per edge), so Mesh::split_edge keeps them (new faces keep their chart,
// corner coordinates are interpolated along the edge), and are written back by commit(). Only
// split faces are copied in and out: a copy of the whole mesh each way was a tenth of dragon's
// Phase II, which edits the mesh twice a round for a few hundred splits.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

namespace rectatlas::chart::detail {

class ClusteringEditor {
 public:
  ClusteringEditor(Mesh& mesh, cluster::Clustering& clustering);
  ClusteringEditor(const ClusteringEditor&) = delete;
  ClusteringEditor& operator=(const ClusteringEditor&) = delete;

  struct Split {
    Vertex vertex;  //!< the new vertex
    //! The new edge's first half-edge: from the new vertex to the old to_vertex(halfedge(e, 0)),
    //! which itself now ends at the new vertex.
    Halfedge tail;
  };
  //! The current coordinates of corner k (of vertices(f)) of face f in its chart's flattening,
  //! also for faces made since the last commit().
  const Eigen::Vector2d& corner_uv(Face f, int k) const {
    if (f.idx() < loaded_.size() && loaded_[f.idx()] == 0) return clustering_.corner_uv[f.idx()][k];
    return corner_uv_[mesh_.halfedges(f)[(k + 2) % 3]];
  }
  //! The current chart of face f and seam flag of edge e, also for those made since the last
  //! commit().
  Index chart(Face f) const {
    if (f.idx() < loaded_.size() && loaded_[f.idx()] == 0) return clustering_.face_cluster[f.idx()];
    return chart_[f];
  }
  bool seam(Edge e) const {
    return e.idx() < edges_at_start_ ? clustering_.edge_seam[e.idx()] != 0 : seam_[e] != 0;
  }
  //! Mesh::split_edge(e, t) (0 < t < 1 along halfedge(e, 0)).
  Split split_edge(Edge e, double t);
  //! Moves face f to chart k with the coordinates uv[j] for vertices(f)[j] in k's flattening.
  //! commit() writes it back but leaves the clusters' face lists to the caller.
  void reassign(Face f, Index k, const std::array<Eigen::Vector2d, 3>& uv);
  //! Writes the split faces back into the clustering (arrays resized, new faces appended to their
  //! cluster's face list). Call after the splits; O(#splits).
  void commit();

 private:
  // Copies face f's values into the attributes, once, before a split changes it.
  void load(Face f);

  Mesh& mesh_;
  cluster::Clustering& clustering_;
  std::size_t faces_at_start_, edges_at_start_;
  std::vector<std::uint8_t> loaded_;  // per face before the last commit: 1 when in the attributes
  std::vector<Face> touched_;         // faces of the last commit that splits changed since
  FaceAttribute<Index> chart_;
  FaceAttribute<std::uint8_t> by_criteria_;
  HalfedgeAttribute<Eigen::Vector2d> corner_uv_;
  EdgeAttribute<std::uint8_t> seam_;
};

}  // namespace rectatlas::chart::detail
