#pragma once
//! \file closest_point.h
//! \brief The closest point of a triangle surface to a query point: a bounding-volume hierarchy
//! over the triangles, built once, and the exact point–triangle distance (Ericson, Real-Time
//! Collision Detection, §5.1.5).

#include <rectatlas/mesh/handle.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace rectatlas::mesh {

//! Triangles as positions and index triples, both owned by the caller.
struct TriangleSpans {
  std::span<const Eigen::Vector3d> positions;
  std::span<const std::array<Index, 3>> triangles;
};

//! A mesh's faces as index triples: triangle f is vertices(Face(f)).
std::vector<std::array<Index, 3>> mesh_triangles(const Mesh& mesh);

//! The closest point of one triangle, or of a whole surface.
struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  //! The triangle's index in the input; kInvalidIndex when nothing lies within the bound.
  Index triangle = kInvalidIndex;
  //! Weights of the triangle's corners (in the order of its index triple), summing to 1.
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  double squared_distance = std::numeric_limits<double>::infinity();
  bool found() const { return triangle != kInvalidIndex; }
};

//! The point of triangle (a, b, c) closest to p, exact up to rounding. A degenerate triangle
//! (collinear or coincident corners) is measured as its three edges. `triangle` is left invalid.
ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

//! A bounding-volume hierarchy over triangles, for closest-point queries.
//! Built by median splits: each node's triangles are halved at the median of their centroids
//! along the longest axis of the centroids' box (ties broken by triangle index), down to leaves
//! of at most 4, so the tree depends on the input alone. The tree copies the vertices it needs;
//! the input may go after the constructor returns. Memory: about 40 bytes per triangle and 24 per
//! vertex, 32 more per triangle while it is built.
//! Queries are const and may run on any number of threads at once.
class TriangleTree {
 public:
  //! threads: for the build, 0 is all cores; the tree is the same for any count.
  //! \throws UsageError when `triangles` is empty, an index is out of range of `positions` or a
  //! corner is not finite.
  explicit TriangleTree(TriangleSpans input, int threads = 0);
  //! The mesh's faces. \throws UsageError when the mesh has no faces.
  explicit TriangleTree(const Mesh& mesh, int threads = 0);

  //! The closest point of the surface to p among those within squared distance
  //! max_squared_distance (inclusive): a bound prunes the search, and with nothing that near the
  //! result is not found(), nor for a non-finite p. Of two triangles equally near, the one the
  //! traversal meets first.
  ClosestPoint closest(const Eigen::Vector3d& p,
                       double max_squared_distance = std::numeric_limits<double>::infinity()) const;

  //! closest(points[i]).squared_distance into out[i], in parallel (threads: 0 is all cores).
  //! Each query starts with the bound that the previous query's triangle gives, so points in a
  //! coherent order (along the surface) go faster; every distance is the same as closest()'s.
  //! \throws UsageError when out and points differ in size.
  void squared_distances(std::span<const Eigen::Vector3d> points, std::span<double> out,
                         int threads = 0) const;

  std::size_t num_triangles() const { return triangles_.size(); }

 private:
  //! A child of a node: count 0 is the inner node nodes_[index], else the leaf of triangles
  //! index … index + count − 1 in leaf order.
  struct Ref {
    Index index = 0, count = 0;
  };
  //! An inner node holds its children's boxes (min xyz, max xyz), in float rounded outward: one
  //! cache line per node, and one visit reads both boxes.
  struct alignas(64) Node {
    std::array<std::array<float, 6>, 2> box;
    std::array<Ref, 2> child;
  };
  struct Builder;
  friend struct Builder;

  void init(TriangleSpans input, int threads);
  void compute_boxes();
  //! The triangle at leaf position i measured from p.
  ClosestPoint at_leaf_position(const Eigen::Vector3d& p, Index i) const;
  //! closest(), and the leaf position of the triangle found (unchanged when none is).
  ClosestPoint search(const Eigen::Vector3d& p, double max_squared_distance,
                      Index& leaf_position) const;

  Ref root_;
  Eigen::Vector3d root_min_, root_max_;
  std::vector<Node> nodes_;                      //!< inner nodes, in depth-first order
  std::vector<Eigen::Vector3d> vertices_;        //!< those of a triangle, as leaves use them
  std::vector<std::array<Index, 3>> triangles_;  //!< into vertices_, in leaf order
  std::vector<std::uint8_t> degenerate_;         //!< per triangle, in leaf order
  std::vector<Index> original_;                  //!< leaf order → input index
};

}  // namespace rectatlas::mesh
