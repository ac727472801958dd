#pragma once
// Edits a mesh while its clustering follows: the clustering's arrays are carried as mesh
// attributes (face → chart, corner coordinates as half-edge corner values, seams per edge), so
// Mesh::split_edge keeps them (new faces keep their chart, corner coordinates are interpolated
// along the edge), and are written back by commit().

#include <rectatlas/cluster.h>
#include <rectatlas/mesh.h>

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
    return corner_uv_[mesh_.halfedges(f)[(k + 2) % 3]];
  }
  //! Mesh::split_edge(e, t) (0 < t < 1 along halfedge(e, 0)).
  Split split_edge(Edge e, double t);
  //! Writes the attributes back into the clustering (arrays resized, new faces appended to their
  //! cluster's face list). Call after the splits; O(#faces), so batch the splits before it.
  void commit();

 private:
  Mesh& mesh_;
  cluster::Clustering& clustering_;
  std::size_t faces_at_start_;
  FaceAttribute<Index> chart_;
  FaceAttribute<std::uint8_t> by_criteria_;
  HalfedgeAttribute<Eigen::Vector2d> corner_uv_;
  EdgeAttribute<std::uint8_t> seam_;
};

}  // namespace rectatlas::chart::detail
