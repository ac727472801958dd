#pragma once
// Redrawing the borders between two or three clusters after the final growth: shortest edge
// paths through the clusters, the faces on either side of the new paths, and flattenings for
// the faces that change cluster. Shared by the border straightening, the junction moves and the
// merging of small clusters.

#include <rectatlas/cluster/cluster.h>

#include <array>
#include <span>

#include "cluster/cluster_state.h"

namespace rectatlas::cluster::detail {

//! Per cluster (ids 0 to the largest in face_cluster), 1 when one of its edges is a seam: the
//! border edits leave such clusters alone.
std::vector<std::uint8_t> seamed_clusters(const ClusterState& state);

//! Two or three clusters whose common borders are redrawn (c is kInvalidIndex for two).
struct ClusterGroup {
  Index a = kInvalidIndex, b = kInvalidIndex, c = kInvalidIndex;
  bool has(Index k) const { return k == a || k == b || (k == c && k != kInvalidIndex); }
  int size() const { return c == kInvalidIndex ? 2 : 3; }
  Index operator[](int i) const { return i == 0 ? a : i == 1 ? b : c; }
};

//! A redrawn group: per member (in the group's order) the faces that join it or whose
//! flattening changed, with their new flattenings.
struct Redrawn {
  std::size_t moved = 0;  //!< faces that change cluster; 0: nothing to commit
  std::array<std::vector<Face>, 3> faces;
  std::array<std::vector<Uv3>, 3> uv;
};

//! Writes a redrawn group into the clustering: the faces listed for each member take that
//! member and their new flattenings, and lose their by-criteria mark (a re-flattened face may
//! stretch beyond the criteria's bound).
void commit(const Redrawn& r, const ClusterGroup& g, ClusterState& state);

//! The shortest paths from one vertex to every vertex of a group (BorderEditor::grow_tree).
struct PathTree {
  Vertex root;
  std::vector<Index> via;              //!< per vertex, the half-edge it was reached by
  std::vector<std::uint64_t> reached;  //!< per vertex, == stamp when reached
  std::uint64_t stamp = 0;
};

//! Works on one group at a time, reading the clusters without changing them. What it finds for
//! a group depends on the group's faces alone (of the others it only asks whether a face is in
//! the group), so disjoint groups can be worked on side by side, one editor per thread.
class BorderEditor {
 public:
  //! max_distortion bounds the distortion of a re-flattened face.
  BorderEditor(const ClusterState& state, double max_distortion);

  Index cluster_across(Halfedge h) const {
    const Face g = mesh_.face(h);
    return g.is_valid() ? cluster_[g.idx()] : kInvalidIndex;
  }
  bool is_border(Edge e) const {
    const Halfedge h = mesh_.halfedge(e, 0);
    const Index p = cluster_across(h), q = cluster_across(mesh_.opposite(h));
    return p != kInvalidIndex && q != kInvalidIndex && p != q;
  }
  //! Where a border chain must end: a third cluster, a crease, the mesh boundary, or a vertex
  //! the two clusters meet at more than once.
  bool is_junction(Vertex v) const;
  //! The border edge at v other than e, on a vertex that is no junction.
  Edge next_border(Vertex v, Edge e) const;
  //! The end of edge e that is not v.
  Vertex other_end(Edge e, Vertex v) const {
    const Halfedge h = mesh_.halfedge(e, 0);
    return mesh_.from_vertex(h) == v ? mesh_.to_vertex(h) : mesh_.from_vertex(h);
  }
  //! Follows the border that arrives at v along edge e on to the next junction and returns it;
  //! the edges passed after e are appended to `edges` (when given). `closed` is set when the
  //! border ends nowhere or comes back to e; the vertex where it stopped is returned then.
  Vertex follow(Vertex v, Edge e, std::vector<Edge>* edges, bool& closed) const;

  //! Makes g the current group; its faces are found by a flood from `start`.
  const std::vector<Face>& select(const ClusterGroup& g, Face start);
  const ClusterGroup& group() const { return group_; }
  //! The current group's faces.
  const std::vector<Face>& faces() const { return faces_; }
  //! Whether a path may pass v: every face around it is in the current group. Remembered per
  //! group, since the junction moves ask it of the same vertices for every candidate.
  bool passable(Vertex v);
  //! The shortest edge path (Dijkstra) from `source` to each of `targets` through the inside of
  //! the group, appended to `path`; its total length, or infinity when a target is unreachable.
  //! The targets are ends only: no path passes through one.
  double shortest_paths(Vertex source, std::span<const Vertex> targets, std::vector<Edge>& path);
  //! The shortest paths from root to every vertex it reaches through the inside of the group;
  //! the vertices in `ends` are reached but not passed through.
  void grow_tree(Vertex root, std::span<const Vertex> ends, PathTree& tree);
  //! Appends the tree's path from v to its root; false when the tree does not reach v.
  bool path_to_root(const PathTree& tree, Vertex v, std::vector<Edge>& path) const;
  //! Gives every face of the group the side of `path` it lies on: the member whose part of the
  //! group's outer border its piece reaches. Returns the faces that change cluster; 0 when none
  //! do or the result is refused (a piece reaches two members or none, a crease would lie inside
  //! a cluster, or a member would not be a disk that touches itself nowhere).
  std::size_t label(const std::vector<Edge>& path);
  //! Gives every face of the group to `into`, emptying `from` (the group's other member);
  //! the faces that change cluster, 0 when refused (a crease would lie inside, or the union is
  //! no disk that touches itself nowhere).
  std::size_t merge(Index from, Index into);
  //! The side label() or merge() gave f, a face of the group.
  Index side(Face f) const { return side_[f.idx()]; }
  //! New flattenings for every member after label(); false when one would flip a face or
  //! distort it beyond the bound.
  bool flatten(Redrawn& out);

 private:
  // The faces that change cluster under side_, 0 when a crease would lie inside a cluster or a
  // member other than `emptied` would not be a disk that touches itself nowhere.
  std::size_t check_sides(Index emptied);
  long euler(Index k);
  // Dijkstra from source; the ends are reached but not passed through. Stops when every end is
  // reached unless `all`. Leaves the reached vertices in touched_ and their distances in dist_.
  std::size_t dijkstra(Vertex source, std::span<const Vertex> ends, bool all,
                       std::vector<Index>& via);
  void trace_back(Vertex v, Vertex source, const std::vector<Index>& via,
                  std::vector<Edge>& path) const;
  bool flatten_side(Index k, int rings, std::vector<Face>& solved, std::vector<Uv3>& out);
  void pin_two(const std::vector<Face>& faces);
  bool solve_conformal(const std::vector<Face>& faces, const std::vector<Vertex>& free);

  static constexpr Index kNone = kInvalidIndex - 1;

  const MeshCache& cache_;
  const Mesh& mesh_;
  const std::vector<Index>& cluster_;
  const std::vector<Uv3>& uv_;
  double max_distortion_;
  ClusterGroup group_;
  std::vector<Face> faces_;  // the group's faces
  std::vector<double> dist_;
  std::vector<Index> via_;  // per vertex, the half-edge Dijkstra reached it by
  std::vector<Index> touched_;
  std::vector<std::uint64_t> vertex_stamp_;
  std::vector<Eigen::Vector2d> vertex_uv_;
  std::vector<std::uint8_t> on_path_;
  std::vector<Index> side_;
  std::vector<std::uint64_t> face_stamp_;
  std::vector<Index> free_index_;            // per vertex, its unknown in the conformal solve
  std::vector<std::uint64_t> face_mark_;     // the stamp of the faces in the current solve
  std::vector<std::uint64_t> inside_stamp_;  // per vertex, the group its inside_ is for
  std::vector<std::uint8_t> inside_;
  std::uint64_t stamp_ = 0;
  std::uint64_t region_ = 0;  // the stamp of the current group's faces
};

}  // namespace rectatlas::cluster::detail
