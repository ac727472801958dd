#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/refine.h>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <queue>
#include <vector>

namespace rectatlas::mesh {
namespace {

// Lengths are ranked in steps of 2^-20 of max_length, so that the order does not depend on the
// last bits of the coordinates (a mesh scaled by 1e-4 rounds differently, and exact near-ties
// would flip) but only on the mesh and the ratio.
constexpr double kRankSteps = 1048576.0;
// Two triangles whose normals differ by less than this (radians) are one plane for the flips.
constexpr double kFlatAngle = 1e-6;
// Only pairs with an angle below this are flipped: flipping well-shaped pairs gains nothing and
// moves Phase I's borders (spot loses 0.02 of SE when every non-Delaunay flat pair is flipped).
constexpr double kSliverAngle = std::numbers::pi / 9.0;
// A flip must beat Delaunay's criterion by this much (radians): cocircular points stay as they
// are instead of flipping back and forth on round-off.
constexpr double kDelaunayMargin = 1e-9;

// Longest-edge bisection with Delaunay flips inside flat regions.
class Refiner {
 public:
  Refiner(Mesh& mesh, const RefineOptions& o)
      : mesh_(mesh), o_(o), scale_(kRankSteps / o.max_length) {}

  RefineResult run() {
    if (o_.flip_flat) {
      for (Edge e : mesh_.edges()) flips_.push_back(e.idx());
      flip_pending();
    }
    for (Edge e : mesh_.edges()) offer(e.idx());
    while (!queue_.empty()) {
      const auto [r, e] = queue_.top();
      // An entry is stale once its edge was split or flipped.
      if (rank(e) != r) {
        queue_.pop();
        continue;
      }
      if (mesh_.num_faces() + 2 > o_.max_faces) {
        result_.stopped = true;
        result_.longest_left = edge_length(mesh_, Edge(e));
        break;
      }
      queue_.pop();
      const std::size_t first_new = mesh_.num_edges();
      const Vertex m = mesh_.split_edge(Edge(e), 0.5);
      ++result_.edges_split;
      offer(e);
      for (std::size_t n = first_new; n < mesh_.num_edges(); ++n) offer(static_cast<Index>(n));
      if (o_.flip_flat) {
        // As in incremental Delaunay insertion: the edges across from the new vertex.
        mesh_.for_each_outgoing(m, [&](Halfedge h) {
          if (!mesh_.is_boundary(h)) flips_.push_back(mesh_.edge(mesh_.next(h)).idx());
        });
        flip_pending();
      }
    }
    return result_;
  }

 private:
  std::int64_t rank(Index e) const {
    // Clamped so that a length absurdly long against max_length still has a rank.
    return static_cast<std::int64_t>(
        std::min(std::floor(edge_length(mesh_, Edge(e)) * scale_), 4e18));
  }
  void offer(Index e) {
    const std::int64_t r = rank(e);
    if (r > static_cast<std::int64_t>(kRankSteps)) queue_.emplace(r, e);
  }

  // Flat, convex, not Delaunay and holding a sliver: flipping e keeps the surface and improves
  // the triangles.
  bool should_flip(Edge e) const {
    const Halfedge h0 = mesh_.halfedge(e, 0), h1 = mesh_.halfedge(e, 1);
    if (mesh_.is_boundary(h0) || mesh_.is_boundary(h1)) return false;
    const Eigen::Vector3d& a = mesh_.position(mesh_.from_vertex(h0));
    const Eigen::Vector3d& b = mesh_.position(mesh_.to_vertex(h0));
    const Eigen::Vector3d& c = mesh_.position(mesh_.to_vertex(mesh_.next(h0)));
    const Eigen::Vector3d& d = mesh_.position(mesh_.to_vertex(mesh_.next(h1)));
    const Eigen::Vector3d n0 = (b - a).cross(c - a), n1 = (a - b).cross(d - b);
    if (!(angle_between(n0, n1) < kFlatAngle)) return false;
    const double at_c = corner_angle(c, a, b), at_d = corner_angle(d, b, a);
    if (!(at_c + at_d > std::numbers::pi + kDelaunayMargin)) return false;
    const double thinnest = std::min({at_c, at_d, corner_angle(a, b, c), corner_angle(b, c, a),
                                      corner_angle(a, d, b), corner_angle(b, a, d)});
    if (!(thinnest < kSliverAngle)) return false;
    // The new triangles (d, c, a) and (c, d, b) must face the same way as the old ones.
    return (c - d).cross(a - d).dot(n0) > 0.0 && (d - c).cross(b - c).dot(n0) > 0.0;
  }

  void flip_pending() {
    // Lawson's flips terminate in a plane; the cap only guards nearly flat round-off.
    std::size_t budget = 8 * mesh_.num_edges() + 64;
    while (!flips_.empty() && budget > 0) {
      const Edge e(flips_.back());
      flips_.pop_back();
      if (!should_flip(e)) continue;
      const Halfedge h0 = mesh_.halfedge(e, 0), h1 = mesh_.halfedge(e, 1);
      const Halfedge around[4] = {mesh_.next(h0), mesh_.prev(h0), mesh_.next(h1), mesh_.prev(h1)};
      if (!mesh_.flip_edge(e)) continue;
      --budget;
      ++result_.edges_flipped;
      for (Halfedge h : around) flips_.push_back(mesh_.edge(h).idx());
      offer(e.idx());
    }
    flips_.clear();
  }

  Mesh& mesh_;
  const RefineOptions& o_;
  double scale_;
  RefineResult result_;
  using Item = std::pair<std::int64_t, Index>;
  struct Later {
    bool operator()(const Item& a, const Item& b) const {
      return a.first != b.first ? a.first < b.first : a.second > b.second;
    }
  };
  // Longest first (Rivara's longest-edge bisection): splitting a triangle's longest edge never
  // makes its angles smaller than half of what they were, so thin triangles do not get thinner.
  std::priority_queue<Item, std::vector<Item>, Later> queue_;
  std::vector<Index> flips_;
};

}  // namespace

Mesh subdivide_midpoint(const Mesh& mesh) {
  const std::size_t nv = mesh.num_vertices();
  std::vector<Eigen::Vector3d> points(nv + mesh.num_edges());
  for (Vertex v : mesh.vertices()) points[v.idx()] = mesh.position(v);
  for (Edge e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e, 0);
    points[nv + e.idx()] =
        0.5 * (mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h)));
  }
  std::vector<std::array<Index, 3>> triangles;
  triangles.reserve(4 * mesh.num_faces());
  for (Face f : mesh.faces()) {
    const auto h = mesh.halfedges(f);
    // Corner i sits between the midpoints of the edges arriving at and leaving vertex i.
    std::array<Index, 3> v{}, m{};
    for (int i = 0; i < 3; ++i) {
      v[i] = mesh.from_vertex(h[i]).idx();
      m[i] = static_cast<Index>(nv + mesh.edge(h[i]).idx());
    }
    triangles.push_back({v[0], m[0], m[2]});
    triangles.push_back({v[1], m[1], m[0]});
    triangles.push_back({v[2], m[2], m[1]});
    triangles.push_back({m[0], m[1], m[2]});
  }
  return Mesh::from_triangles(std::move(points), triangles);
}

std::size_t refine_face_budget(std::size_t faces) {
  return std::max(kRefineGrowth * faces, kRefineFloor);
}

RefineResult bisect_long_edges(Mesh& mesh, const RefineOptions& options) {
  if (!(options.max_length > 0.0) || !std::isfinite(options.max_length))
    throw UsageError(fmt::format("the edge length to refine to must be positive and finite, not {}",
                                 options.max_length));
  if (options.max_faces < mesh.num_faces())
    throw UsageError(fmt::format("the refinement's face limit {} is below the mesh's {} faces",
                                 options.max_faces, mesh.num_faces()));
  return Refiner(mesh, options).run();
}

}  // namespace rectatlas::mesh
