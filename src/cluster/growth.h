#pragma once
// The competitive growth of §4.2–§4.3: frontier faces are flattened into a cluster's parameter
// domain (cases 1–3) and admitted under the candidacy criteria, nearest cluster first.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/geometry2d.h>

#include <limits>
#include <numbers>
#include <queue>
#include <unordered_set>

#include "cluster/edge_grid.h"

namespace rectatlas::cluster::detail {

//! What every growth reads of the mesh, computed once.
struct MeshCache {
  //! Features: edges sharper than the angle, on crease lines (chains of such edges meeting at
  //! vertices) at least min_crease_length long in all.
  MeshCache(const Mesh& mesh, double feature_angle_degrees, double min_crease_length);
  const Mesh& mesh;
  std::vector<Eigen::Vector3d> centroid;  //!< per face
  std::vector<double> area;               //!< per face
  std::vector<double> edge_scale;         //!< per face, its mean edge length
  std::vector<std::uint8_t> feature;      //!< per edge: a crease growth never crosses
  //! Vertices where kPoleValence faces or more meet (a UV sphere's poles, a fanned disc's
  //! centre), in index order: find_seeds() seeds their fans first.
  std::vector<Vertex> poles;
  static constexpr std::size_t kPoleValence = 20;
  double mean_edge = 0.0;
  double total_area = 0.0;

  std::array<Eigen::Vector3d, 3> points(Face f) const;
};

using Uv3 = std::array<Eigen::Vector2d, 3>;

//! Rigid unfolding about the hinge a-b (§4.2 case 1): where pc lands, left of a→b, so that the
//! face (pa, pb, pc) keeps its counter-clockwise orientation across the hinge from the cluster.
Eigen::Vector2d unfold(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                       const Eigen::Vector3d& pc);

//! Whether a face of cluster c other than f has vertex v.
bool touches(const Mesh& mesh, const std::vector<Index>& face_cluster, Index c, Face f, Vertex v);

//! The bounding rectangle of flattened faces in their cluster's frame, and their signed area.
struct UvBox {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  double area = 0.0;
  void add(const Uv3& u) {
    for (const auto& x : u) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const Eigen::Vector2d e1 = u[1] - u[0], e2 = u[2] - u[0];
    area += 0.5 * mesh::cross2(e1, e2);
  }
  //! Area over the rectangle's area; 0 for an empty or flat rectangle.
  double rectangularity() const {
    const Eigen::Vector2d extent = hi - lo;
    const double box = extent.x() * extent.y();
    return box > 0.0 ? area / box : 0.0;
  }
};

//! Rigid flattening of a face: centroid at the origin, its first edge along +u.
Uv3 flatten_alone(const std::array<Eigen::Vector3d, 3>& p);

struct GrowthOptions {
  double stretch_bound = 2.0;
  double cos_smoothness = std::cos(80.0 * std::numbers::pi / 180.0);
  double max_radius = 0.0;     //!< chessboard radius cap in surface units; 0: none
  bool seam_fallback = false;  //!< case 2/3 faces that fail may join as case 1 (cutting a seam)
};

class Growth {
 public:
  Growth(const MeshCache& cache, const GrowthOptions& options);

  // The state of the current growth, per face and per edge.
  std::vector<Index> face_cluster;  //!< kInvalidIndex: unassigned
  std::vector<Uv3> uv;              //!< corner UVs in the face's cluster frame
  std::vector<std::uint8_t> seam;   //!< per edge
  std::vector<std::uint8_t> by_criteria;

  //! Forgets every assignment (frames are kept by the caller).
  void reset();
  //! Assigns face f to cluster c with the given flattening, as its first face.
  void plant(Index c, Face f, const Uv3& flattening, const Eigen::Vector2d& aspect);
  //! Grows the planted clusters until no frontier face is admissible. With ignore_criteria
  //! (the final growth of §4.6) only the disk topology and orientation are enforced.
  void grow(bool ignore_criteria);
  //! Whether the final growth may attach a face by one edge where it touches its cluster along
  //! another too, cutting a seam (the cluster then borders itself). Default true.
  void set_final_seams(bool allowed) { final_seams_ = allowed; }
  //! Offers every frontier face to its clusters once more, under the criteria, in the clusters'
  //! current frames, with cos_smoothness for the smoothness test of this retry alone.
  void retry_frontier(double cos_smoothness);
  std::size_t faces_added() const { return clock_; }
  //! Marks f as taken by a cluster this growth does not grow (`others`, an id no planted
  //! cluster has): f stands still, and borders with it are final like any neighbour's.
  void freeze(Face f, Index others) { face_cluster[f.idx()] = others; }
  //! Takes over the faces `other` gave to the clusters c of group `group`
  //! (cluster_group[c] == group), with their flattenings and their edges' seams.
  void adopt(const Growth& other, const std::vector<std::uint8_t>& cluster_group,
             std::uint8_t group);

 private:
  struct Candidate {
    Uv3 uv;
    std::uint8_t glued = 0;     // bit k: edge k of the face is glued to the cluster
    bool inherits_all = false;  // case 2/3: no distance test (§4.3)
    double distance = 0.0;
  };
  struct Entry {
    double distance;
    Index cluster;
    Index face;
    bool operator>(const Entry& o) const {
      if (distance != o.distance) return distance > o.distance;
      if (cluster != o.cluster) return cluster > o.cluster;
      return face > o.face;
    }
  };

  // Neighbour of f across its edge k when it is in cluster c and the edge can be glued.
  Face glue_neighbour(Index c, Face f, int k) const;
  Eigen::Vector2d uv_of(Face g, Vertex v) const;
  //! The edges of f glued to c, most recently added neighbour first; returns their count.
  int glued_edges(Index c, Face f, int out[3]) const;
  // Case 1: the free vertex opposite edge k, unfolded about the hinge, with the look-ahead.
  bool flatten_case1(Index c, Face f, int k, Candidate& out, bool lookahead = true) const;
  // Case 2/3: inherit all three coordinates across edges k1, k2 (sharing one vertex).
  bool flatten_inherit(Index c, Face f, int k1, int k2, Candidate& out) const;
  bool fan_closes(Index c, Face f, int k1, int k2) const;
  //! Flattens f for c and tests the criteria; true when admissible (out is then filled).
  bool evaluate(Index c, Face f, bool ignore_criteria, Candidate& out) const;
  bool passes(Index c, Face f, const Candidate& cand, bool ignore_criteria) const;
  bool folds_over(Index c, Face f, const Candidate& cand) const;
  bool breaks_smoothness(Index c, Face f, const Candidate& cand) const;
  double chessboard(Index c, const Eigen::Vector2d& p) const;

  void add(Index c, Face f, const Candidate& cand, bool ignore_criteria);
  //! Records that f failed for c; its shared edges become final boundary of c when final_border
  //! (a face kept out only by the smoothness test does not, or every rejection would fence in
  //! the next face and the border would freeze).
  void reject(Index c, Face f, bool final_border);
  void schedule_neighbours(Index c, Face f);
  //! Queue key of f for c: its distance, or in the final growth its face steps from c's border
  //! before the final growth, then its distance.
  double key(Index c, Face f, double distance) const;
  void mark_final(Index c, Halfedge h);
  //! The grid of every cluster's boundary and final edges from the current flattenings.
  void rebuild_grid();

  const MeshCache& cache_;
  const Mesh& mesh_;
  GrowthOptions options_;
  std::vector<Eigen::Vector2d> aspect_;  // per cluster
  std::vector<double> radius_;           // per cluster: its size cap (0: none)
  std::vector<std::uint64_t> added_at_;  // per face: the clock when it was added
  std::vector<std::uint32_t> steps_;     // per face: face steps from where the final growth began
  double distance_scale_ = 1.0;          // above any chessboard distance on the mesh
  bool final_ = false;                   // the current grow() ignores the criteria
  std::uint64_t clock_ = 0;
  mutable bool last_smooth_ = false;
  bool final_seams_ = true;
  EdgeGrid grid_;
  //! The clusters a face failed for: two per face inline (nearly every face fails for at most
  //! two), the rest as (cluster << 32 | face).
  std::vector<std::array<Index, 2>> failed_for_;
  std::unordered_set<std::uint64_t> failed_more_;
  bool failed(Index c, Face f) const;
  void clear_failed();
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
  std::vector<std::pair<Index, Index>> immediate_;  // case-2 faces admitted ahead of the heap
};

}  // namespace rectatlas::cluster::detail
