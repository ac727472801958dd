#pragma once
//! \file cluster.h
//! \brief Phase I: rectangular cluster formation (Carr et al. 2006, §4).
//!
//! Shape-constrained k-means over faces: each cluster grows from its centre face while its
//! frontier faces are flattened into its parameter domain (§4.2) and admitted only when they pass
//! the candidacy criteria (§4.3: chessboard distance, distortion, fold-over, boundary smoothness);
//! after every growth the cluster is re-centred and re-oriented by principal components (§4.4);
//! seeds are added by an advancing front in the largest gaps (§4.5) until the unassigned area is
//! small (§4.6, automated), and a final growth assigns what is left.
//!
//! Every cluster is a topological disk once it is cut along its seams: edges between two of its
//! own faces where its flattening is discontinuous (the self-bordering charts of §5.1).

#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rectatlas::cluster {

//! The candidacy criteria of the growth (§4.3), and the creases it never crosses.
struct GrowthCriteria {
  //! Distortion bound of Sorkine et al. 2002: max(Γ, 1/γ) of a face's flattening (1 = isometric).
  double stretch_bound = 2.0;
  //! Boundary smoothness angle α of §4.3, degrees: a frontier face whose centroid lies within α
  //! of the outward quantized normal of a nearby final-boundary edge is not admitted.
  double smoothness_angle = 80.0;
  //! The same test, in degrees, in the retry after the last iteration, which offers every
  //! frontier face to its clusters once more under the criteria (§4.6). A face the retry turns
  //! down goes to the final growth, which tests no criterion at all; a looser angle here places
  //! more of them under the stretch and fold-over tests instead. 30°: the unassigned area before
  //! the final growth falls by 30–75% on the shared meshes (gargoyle 2.7% → 1.8%, dragon 3.3% →
  //! 1.6%) at the same mean SE (docs/cluster.md).
  double retry_smoothness_angle = 30.0;
  //! Edges whose dihedral angle exceeds this (degrees) are features: growth never crosses them,
  //! and seeds keep away from them. 180 disables.
  double feature_angle = 80.0;
  //! ... when they lie on a crease line (sharp edges chained at vertices) at least this long, as
  //! a multiple of the chart radius (ClusterOptions::max_chart_radius, its default when that is
  //! 0). Scans have many short sharp runs that are noise; every chart would wrap around them.
  //! 0: every sharp edge counts.
  double min_crease_length = 1.0;
};

//! Where new clusters start (§4.5), and when seeding stops (§4.6, automated).
struct SeedingOptions {
  //! Seeding stops when the unassigned area is below this fraction of the surface...
  double max_unassigned_fraction = 0.02;
  //! ... and no unassigned region is larger than this fraction of the median cluster area.
  double max_gap_fraction = 0.25;
  //! While the unassigned area is above max_unassigned_fraction but no region is that large
  //! (thin slivers between clusters, typical of bumpy scans), regions of at least this fraction
  //! of the median cluster area are seeded as well. 0 seeds every region.
  double min_seed_gap_fraction = 0.05;
  //! Seed the clusters on a lattice along a smooth cross field (spacing 1.6 × the chart
  //! radius, straight walks on the surface), each new cluster's square along the field, instead
  //! of by farthest-point sampling: the clusters tile more like a grid and leave fewer gaps to
  //! seed. Off by default: at 1024 it gives fandisk SE 0.917 with 61 charts (0.906 with 93
  //! without), spot 0.864 (0.851; both with the CLI's --refine auto), a height field 0.916 (0.898),
  //! a flat square sheet 0.990 (0.933), the bunny 0.878 (0.869), the same on the horse, lower on
  //! feline, demosthenes, gargoyle and dragon (docs/cluster.md).
  bool lattice_seeds = false;
  //! With lattice_seeds, the length over which the cross field follows the curvature
  //! directions, as a multiple of the chart radius; it is smooth below that.
  double field_smoothing = 2.0;
};

//! The k-means iterations of §4.4–§4.5.
struct KMeansOptions {
  //! Each k-means iteration after the first, on meshes of 20K faces or more with 32 clusters or
  //! more, splits the clusters into two groups by where their centre faces lie (along the mesh's
  //! x, y, z axes in turn) and regrows the groups side by side, each in its own territory: the
  //! faces the other group had stand still, so the borders between the groups keep their last
  //! place for that iteration, so two cores share the growth (docs/cluster.md); the result does
  //! not depend on the thread count. Off: one growth per iteration, as in the paper.
  bool split_growth = true;
  //! k-means iterations after the last seed was added, to let the clusters settle.
  int settle_iterations = 2;
  //! Hard cap on growth iterations (each regrows every cluster).
  int max_iterations = 12;
};

//! The border edits after the final growth, in the order they run.
struct BorderEditOptions {
  //! After the final growth, replace each border between two clusters by the shortest edge path
  //! between its ends through them, where both stay disks (see docs/cluster.md).
  bool straighten_borders = true;
  //! Passes of junction moves after that: each vertex where three clusters meet may move to
  //! where the three are closer to rectangles, its three borders redrawn as shortest paths.
  //! One pass raises the median rectangularity by 0.01–0.03 and the SE after Phase II by 0.01
  //! on average over the shared meshes; a second pass adds about 0.007 of rectangularity but no
  //! SE, for the same time again (docs/cluster.md). 0: none.
  int junction_passes = 1;
  //! Then every cluster whose area is below this fraction of the median cluster's joins the
  //! neighbour it shares the longest border with, where the union is a disk that touches itself
  //! nowhere: a chart of a few faces gets a rectangle of a few texels and stretches badly.
  //! 0.1 merges 48 of dragon's 432 clusters (SE after Phase II 0.757 → 0.766 averaged over
  //! three chart sizes and two resolutions) and at most two on the other shared meshes
  //! (docs/cluster.md). 0: none.
  double merge_below = 0.1;
};

struct ClusterOptions {
  //! Chart-size hint: the largest chessboard radius of a cluster, as a fraction of
  //! sqrt(surface area). Smaller gives more charts; the default gives about the paper's counts
  //! (bunny 66 vs 64). 0: no limit, distortion alone bounds the charts (few, large, irregular).
  double max_chart_radius = 0.09;
  //! The paper's fallback (§4.2): a case-2/3 face that fails joins as case 1 about the edge it
  //! shares with the most recent face, cutting a seam into the cluster; and the final growth
  //! attaches the faces it cannot place otherwise through seams. Off by default: a slit is
  //! squashed in Phase II and keeps its cluster's grown borders, so those faces become clusters
  //! of their own instead, and no cluster has a seam.
  bool seam_fallback = false;
  GrowthCriteria criteria;    //!< which faces a cluster admits (§4.3)
  SeedingOptions seeding;     //!< where clusters start and when seeding stops (§4.5, §4.6)
  KMeansOptions kmeans;       //!< the iterations (§4.4)
  BorderEditOptions borders;  //!< the edits after the final growth
  //! Worker threads (0: all cores). Results never depend on it.
  int threads = 0;
  //! Called after each iteration with (iteration, clusters, unassigned fraction); return false
  //! to stop early (the final growth still runs). May be empty.
  std::function<bool(int, std::size_t, double)> progress;
};

//! A cluster's frame (§4.1, §4.4): its parameter domain has the centre of mass at the origin and
//! the principal axes along u and v.
struct ClusterFrame {
  Face centre_face;
  double theta = 0.0;  //!< rotation of the last re-orientation, radians
  //! Aspect (a_u, a_v) of eq. (1), a_u·a_v = 1, a_u/a_v = sqrt(λ_u/λ_v) of the covariance (eq. 2).
  Eigen::Vector2d aspect{1.0, 1.0};
};

struct Cluster {
  std::vector<Face> faces;
  ClusterFrame frame;
  double area = 0.0;            //!< surface area
  double max_distortion = 1.0;  //!< max over faces of max(Γ, 1/γ) of the flattening
  //! Area of the flattening / area of its bounding rectangle in the frame.
  double rectangularity = 0.0;
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();  //!< bounding-rectangle size in the frame
};

struct ClusterStats {
  int iterations = 0;
  std::size_t seeds_added = 0;
  //! Unassigned area / surface area just before the final growth.
  double unassigned_fraction_before_final = 0.0;
  std::size_t faces_in_final_growth = 0;
  //! Borders replaced by shortest paths after the final growth, and the faces that moved.
  std::size_t borders_straightened = 0;
  std::size_t faces_straightened = 0;
  //! Junctions of three clusters moved, and the faces that changed cluster with them.
  std::size_t junctions_moved = 0;
  std::size_t faces_moved_at_junctions = 0;
  //! Small clusters merged into a neighbour (merge_below).
  std::size_t clusters_merged = 0;
  //! Faces moved to a neighbour after the final growth to straighten a border.
  std::size_t faces_smoothed = 0;
  double seconds_field = 0.0;  //!< the cross field of lattice_seeds
  double seconds_seeding = 0.0;
  double seconds_growth = 0.0;
  double seconds_realign = 0.0;
  //! The final growth and everything after it; of which the border edits alone:
  double seconds_final = 0.0;
  double seconds_straighten = 0.0;
  double seconds_junctions = 0.0;
  double seconds_merge = 0.0;  //!< the merging and the smoothing
  double seconds_total = 0.0;
};

struct Clustering {
  std::vector<Index> face_cluster;  //!< per face, its cluster
  //! Per face, the flattening of vertices(f)[k] in its cluster's frame, in surface length units.
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uv;
  //! Per edge: 1 when both faces are in the same cluster but its flattening is cut there.
  std::vector<std::uint8_t> edge_seam;
  //! Per face: 1 when it was admitted under all candidacy criteria (0: by the final growth).
  std::vector<std::uint8_t> by_criteria;
  std::vector<Cluster> clusters;
  ClusterStats stats;
};

//! Clusters the faces of a mesh. Deterministic. Works on any Mesh (several components, open
//! boundaries, any genus, a single triangle).
//! \throws UsageError for invalid options.
Clustering cluster(const Mesh& mesh, const ClusterOptions& options = {});

//! The chart radius in surface units: max_chart_radius × sqrt(surface area), with the default
//! fraction when max_chart_radius is 0 (the unit of min_crease_length and of `--refine`).
double chart_radius(const Mesh& mesh, const ClusterOptions& options);

//! Distortion max(Γ, 1/γ) of the map from a 3D triangle to its flattening; +infinity when the
//! flattening is degenerate or flipped.
double distortion(const std::array<Eigen::Vector3d, 3>& p, const std::array<Eigen::Vector2d, 3>& u);

//! Checks what cluster() guarantees: every face in one cluster, each cluster a disk once cut along
//! its seams, flattenings glued continuously across non-seam edges, no flipped flattened face.
//! Empty when all hold, else the first violation.
std::string check_clustering(const Mesh& mesh, const Clustering& clustering);

}  // namespace rectatlas::cluster
