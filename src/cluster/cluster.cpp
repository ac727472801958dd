#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/stopwatch.h>

#include <fmt/format.h>
#include <tbb/parallel_invoke.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <rectatlas/cluster/carry.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/renumber.h>
#include "cluster/cluster_state.h"
#include "cluster/growth.h"
#include "cluster/lattice_seeds.h"
#include "cluster/merge_small.h"
#include "cluster/move_junctions.h"
#include "cluster/realign.h"
#include "cluster/seeds.h"
#include "cluster/smooth_borders.h"
#include "cluster/straighten_borders.h"
#include "cluster/territories.h"

namespace rectatlas::cluster {
namespace {

double cos_degrees(double degrees) { return std::cos(degrees * std::numbers::pi / 180.0); }

void check_options(const ClusterOptions& o) {
  const auto fail = [](const std::string& what) { throw UsageError("cluster options: " + what); };
  if (!(o.criteria.stretch_bound >= 1.0))
    fail(fmt::format("stretch_bound {} must be >= 1", o.criteria.stretch_bound));
  if (!(o.criteria.smoothness_angle >= 0.0 && o.criteria.smoothness_angle <= 180.0))
    fail(fmt::format("smoothness_angle {} must be in [0, 180] degrees",
                     o.criteria.smoothness_angle));
  if (!(o.criteria.retry_smoothness_angle >= 0.0 && o.criteria.retry_smoothness_angle <= 180.0))
    fail(fmt::format("retry_smoothness_angle {} must be in [0, 180] degrees",
                     o.criteria.retry_smoothness_angle));
  if (!(o.criteria.feature_angle > 0.0 && o.criteria.feature_angle <= 180.0))
    fail(fmt::format("feature_angle {} must be in (0, 180] degrees", o.criteria.feature_angle));
  if (!(o.max_chart_radius >= 0.0)) fail("max_chart_radius must be >= 0");
  if (!(o.criteria.min_crease_length >= 0.0) || !std::isfinite(o.criteria.min_crease_length))
    fail("min_crease_length must be >= 0 and finite");
  if (!(o.seeding.max_unassigned_fraction >= 0.0 && o.seeding.max_unassigned_fraction < 1.0))
    fail("max_unassigned_fraction must be in [0, 1)");
  if (!(o.seeding.max_gap_fraction >= 0.0)) fail("max_gap_fraction must be >= 0");
  if (!(o.seeding.min_seed_gap_fraction >= 0.0)) fail("min_seed_gap_fraction must be >= 0");
  if (o.threads < 0) fail("threads must be >= 0");
  if (o.kmeans.settle_iterations < 0 || o.kmeans.max_iterations < 1)
    fail("settle_iterations must be >= 0 and max_iterations >= 1");
  if (o.borders.junction_passes < 0)
    fail(fmt::format("junction_passes {} must be >= 0", o.borders.junction_passes));
  if (!(o.borders.merge_below >= 0.0 && o.borders.merge_below <= 1.0))
    fail(fmt::format("merge_below {} must be in [0, 1]", o.borders.merge_below));
  if (!(o.seeding.field_smoothing > 0.0 && std::isfinite(o.seeding.field_smoothing)))
    fail(fmt::format("field_smoothing {} must be positive and finite", o.seeding.field_smoothing));
}

// The crease length, in surface units, below which sharp edges are not features.
double min_crease_length(const Mesh& mesh, const ClusterOptions& o) {
  return o.criteria.min_crease_length * chart_radius(mesh, o);
}

// Fewest clusters and faces for which an iteration's growth is split in two
// (KMeansOptions::split_growth); a growth of fewer faces takes under 20 ms.
constexpr std::size_t kMinSplitClusters = 32;
constexpr std::size_t kMinSplitFaces = 20000;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

class Driver {
 public:
  Driver(const Mesh& mesh, const ClusterOptions& options)
      : options_(options),
        cache_(mesh, options.criteria.feature_angle, min_crease_length(mesh, options)),
        growth_(cache_, growth_options()),
        other_(cache_, growth_options()) {}

  Clustering run();

 private:
  detail::GrowthOptions growth_options() const {
    detail::GrowthOptions g;
    g.stretch_bound = options_.criteria.stretch_bound;
    g.cos_smoothness = cos_degrees(options_.criteria.smoothness_angle);
    g.max_radius = options_.max_chart_radius * std::sqrt(cache_.total_area);
    g.seam_fallback = options_.seam_fallback;
    return g;
  }
  //! Plants new clusters at the seeds and grows them alone, the others staying in place (§4.5).
  std::size_t add_seeds(double min_region_area, double spacing_area, bool ignore_criteria);
  void realign(std::size_t first);
  //! One k-means step: every cluster regrows from its centre face in its current frame;
  //! split along `axis` (0–2) into two growths side by side, or as one when axis < 0.
  void regrow(int axis);
  double median_cluster_area() const;
  //! Drops the clusters that have no face left, renumbering the others in order.
  void drop_empty_clusters();
  //! Unassigned area as a fraction of the surface.
  double unassigned_fraction(const detail::Gaps& gaps) const {
    return cache_.total_area > 0.0 ? gaps.unassigned_area / cache_.total_area : 0.0;
  }
  detail::ClusterState state() {
    return {cache_, growth_.face_cluster, growth_.uv, growth_.seam, growth_.by_criteria};
  }

  // The steps of run(), in order.
  void make_cross_field(mesh::Stopwatch start);
  //! The first seeds, then k-means iterations until the gaps are seeded and the clusters have
  //! settled (§4.4–§4.6).
  void iterate();
  //! One iteration: regrow, re-align, seed the gaps; false when the clusters have settled or
  //! the progress callback stops them.
  bool iteration(int it, int& settled);
  //! Seeds the gaps the iteration left; how many seeds were added.
  std::size_t seed_gaps(const detail::Gaps& gaps, double unassigned);
  void retry_frontier();
  //! Gives every face a cluster (§4.6): the final growth, then clusters of their own for the
  //! pieces no cluster takes.
  void final_growth();
  //! The border straightening, the junction moves, the merging and the smoothing.
  void edit_borders();
  Clustering result() const;

  ClusterOptions options_;
  detail::MeshCache cache_;
  detail::Growth growth_;
  detail::Growth other_;  // the second group's growth of a split iteration
  std::vector<ClusterFrame> frames_;
  ClusterStats stats_;
  std::optional<detail::CrossField> field_;  // with lattice_seeds
  bool lattice_done_ = false;                // the first seeds came from the lattice
};

double Driver::median_cluster_area() const {
  std::vector<double> area(frames_.size(), 0.0);
  for (std::size_t f = 0; f < growth_.face_cluster.size(); ++f)
    if (growth_.face_cluster[f] != kInvalidIndex) area[growth_.face_cluster[f]] += cache_.area[f];
  return median(area);
}

void Driver::drop_empty_clusters() {
  std::vector<Index> renumbered(frames_.size(), kInvalidIndex);
  for (Index c : growth_.face_cluster) renumbered[c] = 0;
  std::vector<ClusterFrame> kept;
  for (std::size_t c = 0; c < frames_.size(); ++c)
    if (renumbered[c] == 0) {
      renumbered[c] = static_cast<Index>(kept.size());
      kept.push_back(frames_[c]);
    }
  for (Index& c : growth_.face_cluster) c = renumbered[c];
  frames_ = std::move(kept);
}

void Driver::realign(std::size_t first) {
  const mesh::Stopwatch t;
  const auto groups = detail::members(growth_.face_cluster, frames_.size());
  // Each cluster moves only its own faces' flattenings: the result is the same on any thread.
  mesh::parallel_for(first, frames_.size(), 1, [&](std::size_t c) {
    detail::realign(cache_, groups[c], growth_.uv, frames_[c]);
  });
  stats_.seconds_realign += t.seconds();
}

void Driver::regrow(int axis) {
  const std::size_t clusters = frames_.size();
  std::vector<detail::Uv3> centre_uv(clusters);
  std::vector<Face> centres(clusters);
  for (std::size_t c = 0; c < clusters; ++c) {
    centres[c] = frames_[c].centre_face;
    centre_uv[c] = growth_.uv[centres[c].idx()];
  }
  const auto plant = [&](detail::Growth& g, const std::vector<std::uint8_t>* group, int which) {
    for (std::size_t c = 0; c < clusters; ++c)
      if (!group || (*group)[c] == which)
        g.plant(static_cast<Index>(c), centres[c], centre_uv[c], frames_[c].aspect);
  };
  if (axis < 0) {
    growth_.reset();
    plant(growth_, nullptr, 0);
    growth_.grow(false);
    return;
  }
  const auto split = detail::split_territories(cache_, growth_.face_cluster, centres, axis);
  // One id no cluster has stands for every face of the other territory.
  const auto others = static_cast<Index>(clusters);
  const auto grow_group = [&](detail::Growth& g, std::uint8_t s) {
    g.reset();
    for (std::size_t f = 0; f < split.face_group.size(); ++f)
      if (split.face_group[f] != s) g.freeze(Face(static_cast<Index>(f)), others);
    plant(g, &split.cluster_group, s);
    g.grow(false);
  };
  tbb::parallel_invoke([&] { grow_group(growth_, 0); }, [&] { grow_group(other_, 1); });
  for (std::size_t f = 0; f < split.face_group.size(); ++f)
    if (split.face_group[f] != 0) growth_.face_cluster[f] = kInvalidIndex;
  growth_.adopt(other_, split.cluster_group, 1);
}

std::size_t Driver::add_seeds(double min_region_area, double spacing_area, bool ignore_criteria) {
  mesh::Stopwatch t;
  std::vector<Face> seeds;
  if (field_ && !lattice_done_) {
    lattice_done_ = true;
    // 1.6 R, about the farthest-point sampling's spacing: the capped squares, 2R across, overlap
    // their neighbours' reach a little, so no gap is left between them.
    seeds = detail::lattice_seeds(cache_, *field_, growth_.face_cluster,
                                  1.6 * growth_options().max_radius);
  } else {
    seeds = detail::find_seeds(cache_, growth_.face_cluster, min_region_area, spacing_area);
  }
  stats_.seconds_seeding += t.lap();
  const std::size_t first = frames_.size();
  for (Face s : seeds) {
    ClusterFrame frame;
    frame.centre_face = s;
    const auto c = static_cast<Index>(frames_.size());
    frames_.push_back(frame);
    // A new cluster starts square, a = (1, 1), until its first re-alignment (§4.5); with a
    // field, its square's sides along it.
    detail::Uv3 uv = detail::flatten_alone(cache_.points(s));
    if (field_) {
      const Eigen::Rotation2Dd turn(-0.25 * detail::field_angle4(*field_, cache_.points(s), uv, s));
      for (auto& x : uv) x = turn * x;
    }
    growth_.plant(c, s, uv, Eigen::Vector2d::Ones());
  }
  growth_.grow(ignore_criteria);
  stats_.seconds_growth += t.seconds();
  realign(first);
  stats_.seeds_added += seeds.size();
  return seeds.size();
}

void Driver::make_cross_field(mesh::Stopwatch start) {
  // The lattice's spacing follows the size cap, so it needs one.
  if (options_.seeding.lattice_seeds && options_.max_chart_radius > 0.0) {
    field_ =
        detail::cross_field(cache_, options_.seeding.field_smoothing * growth_options().max_radius);
    stats_.seconds_field = start.seconds();
  }
}

void Driver::iterate() {
  // With a size cap the charts' area is known in advance: seed them all at once by farthest-point
  // sampling (about one per square of side 2R, less what borders and creases take); otherwise one
  // seed per component first, and its grown area sets the spacing of the next seeds (§4.5).
  const double radius = growth_options().max_radius;
  add_seeds(0.0, radius > 0.0 ? 0.6 * 4.0 * radius * radius : 0.0, false);
  int settled = 0;
  for (int it = 0; it < options_.kmeans.max_iterations; ++it)
    if (!iteration(it, settled)) break;
}

bool Driver::iteration(int it, int& settled) {
  const mesh::Stopwatch t;
  // The first iteration regrows the seeds' clusters whole (splitting it too cost 0.002–0.006
  // of mean SE over the shared meshes at three chart sizes). With few clusters most of them
  // would touch the frozen border between the groups (a 32 × 16 torus without a size cap:
  // 13 clusters instead of 6), so they grow as one.
  const bool split = options_.kmeans.split_growth && it > 0 &&
                     frames_.size() >= kMinSplitClusters &&
                     cache_.mesh.num_faces() >= kMinSplitFaces;
  regrow(split ? (it - 1) % 3 : -1);
  stats_.seconds_growth += t.seconds();
  realign(0);
  stats_.iterations = it + 1;

  const detail::Gaps gaps = detail::measure_gaps(cache_, growth_.face_cluster);
  const double unassigned = unassigned_fraction(gaps);
  if (options_.progress && !options_.progress(it, frames_.size(), unassigned)) return false;
  if (seed_gaps(gaps, unassigned) > 0) {
    settled = 0;
    return true;
  }
  return ++settled <= options_.kmeans.settle_iterations;
}

std::size_t Driver::seed_gaps(const detail::Gaps& gaps, double unassigned) {
  // §4.6, automated: seed every gap larger than a fraction of the median cluster, spacing the
  // seeds by the median cluster area, until no such gap is left; then let the clusters settle.
  const SeedingOptions& o = options_.seeding;
  const double median_area = median_cluster_area();
  const bool gappy = unassigned > o.max_unassigned_fraction ||
                     gaps.largest_region_area > o.max_gap_fraction * median_area;
  std::size_t added = gappy ? add_seeds(o.max_gap_fraction * median_area, median_area, false) : 0;
  // Gaps left by the criteria on bumpy scans are many thin slivers, none that large; while
  // their area is above the bound, every sliver region of some size gets a seed too (§4.5's
  // feature-driven seeding, scaled down). Gargoyle and dragon get about the paper's counts.
  if (added == 0 && unassigned > o.max_unassigned_fraction)
    added = add_seeds(o.min_seed_gap_fraction * median_area, median_area, false);
  return added;
}

void Driver::retry_frontier() {
  const mesh::Stopwatch t;
  // Each retry admits faces the last one made reachable; a few rounds take nearly all. The
  // faces it turns down go to the final growth, which tests nothing: its smoothness test is
  // looser, so that more of them join under the stretch and fold-over tests.
  const double cos_retry = cos_degrees(options_.criteria.retry_smoothness_angle);
  for (int round = 0; round < 4; ++round) {
    const std::size_t before = growth_.faces_added();
    growth_.retry_frontier(cos_retry);
    if (growth_.faces_added() == before) break;
  }
  stats_.seconds_growth += t.seconds();
}

void Driver::final_growth() {
  std::size_t unassigned_faces = 0;
  for (Index c : growth_.face_cluster) unassigned_faces += c == kInvalidIndex ? 1 : 0;
  stats_.faces_in_final_growth = unassigned_faces;
  // Seams make self-bordering charts, whose slits Phase II can squash onto one side of the
  // rectangle, and a seamed cluster keeps its grown borders: first give every face a cluster it
  // joins without one. The faces left would pinch every cluster they touch; with the paper's
  // seam fallback they join through seams, otherwise they become clusters of their own below
  // (the 1M creature: 16 seam edges and 28 charts split off in Phase II, against none and 1).
  growth_.set_final_seams(false);
  growth_.grow(true);
  if (options_.seam_fallback) {
    growth_.set_final_seams(true);
    growth_.grow(true);
  }
  // Pieces no cluster takes (small components, regions fenced off by creases, the faces above)
  // get their own.
  while (std::find(growth_.face_cluster.begin(), growth_.face_cluster.end(), kInvalidIndex) !=
         growth_.face_cluster.end()) {
    add_seeds(0.0, 0.0, false);
    growth_.grow(true);
  }
}

void Driver::edit_borders() {
  const BorderEditOptions& o = options_.borders;
  // Re-flattened faces may stretch more than the criteria allow, as final-growth faces do;
  // three times the bound keeps the borders that would swap a jagged edge for a squashed cap.
  const double max_distortion = 3.0 * options_.criteria.stretch_bound;
  mesh::Stopwatch t;
  if (o.straighten_borders) {
    const auto straightened = detail::straighten_borders(state(), max_distortion);
    stats_.borders_straightened = straightened.borders;
    stats_.faces_straightened = straightened.faces;
  }
  stats_.seconds_straighten = t.lap();
  for (int pass = 0; pass < o.junction_passes; ++pass) {
    // The moves are judged by each cluster's box in its frame: bring the frames up to date.
    realign(0);
    const auto moved = detail::move_junctions(state(), max_distortion);
    stats_.junctions_moved += moved.junctions;
    stats_.faces_moved_at_junctions += moved.faces;
    if (moved.junctions == 0) break;
  }
  stats_.seconds_junctions = t.lap();
  if (o.merge_below > 0.0) {
    // A chart of a few faces gets a rectangle of a few texels and stretches badly; the border
    // edits above leave fewer pinches, so most such clusters can now join a neighbour.
    stats_.clusters_merged = detail::merge_small_clusters(state(), max_distortion,
                                                          o.merge_below * median_cluster_area());
    if (stats_.clusters_merged > 0) drop_empty_clusters();
  }
  stats_.faces_smoothed = detail::smooth_borders(state());
  stats_.seconds_merge = t.lap();
}

Clustering Driver::result() const {
  Clustering out;
  out.face_cluster = growth_.face_cluster;
  out.corner_uv = growth_.uv;
  out.edge_seam = growth_.seam;
  out.by_criteria = growth_.by_criteria;
  const auto groups = detail::members(out.face_cluster, frames_.size());
  out.clusters.resize(frames_.size());
  for (std::size_t c = 0; c < frames_.size(); ++c) {
    Cluster& k = out.clusters[c];
    k.faces = groups[c];
    k.frame = frames_[c];
    detail::UvBox box;
    for (Face f : k.faces) {
      const auto& u = out.corner_uv[f.idx()];
      k.area += cache_.area[f.idx()];
      k.max_distortion = std::max(k.max_distortion, distortion(cache_.points(f), u));
      box.add(u);
    }
    k.extent = box.hi - box.lo;
    k.rectangularity = std::min(1.0, box.rectangularity());
  }
  return out;
}

Clustering Driver::run() {
  const mesh::Stopwatch start;
  make_cross_field(start);
  iterate();
  retry_frontier();
  stats_.unassigned_fraction_before_final =
      unassigned_fraction(detail::measure_gaps(cache_, growth_.face_cluster));
  const mesh::Stopwatch t;
  final_growth();
  edit_borders();
  stats_.seconds_final = t.seconds();
  realign(0);
  Clustering out = result();
  stats_.seconds_total = start.seconds();
  out.stats = stats_;
  return out;
}

}  // namespace

double distortion(const std::array<Eigen::Vector3d, 3>& p,
                  const std::array<Eigen::Vector2d, 3>& u) {
  // The face in its own plane: x along p1 - p0.
  const Eigen::Vector3d e1 = p[1] - p[0];
  const Eigen::Vector3d e2 = p[2] - p[0];
  const double l1 = e1.norm();
  const double cross = e1.cross(e2).norm();
  const double uv_area = mesh::orient2(u[0], u[1], u[2]);
  if (!(l1 > 0.0) || !(cross > 0.0) || !(uv_area > 0.0))
    return std::numeric_limits<double>::infinity();
  Eigen::Matrix2d local;
  local << l1, e1.dot(e2) / l1, 0.0, cross / l1;
  Eigen::Matrix2d param;
  param << (u[1] - u[0]).x(), (u[2] - u[0]).x(), (u[1] - u[0]).y(), (u[2] - u[0]).y();
  // Jacobian of surface → parameter domain; its singular values Γ ≥ γ.
  const Eigen::Matrix2d j = param * local.inverse();
  const double a = j.col(0).squaredNorm(), b = j.col(0).dot(j.col(1)), c = j.col(1).squaredNorm();
  const double root = std::sqrt((a - c) * (a - c) + 4.0 * b * b);
  const double big = std::sqrt(0.5 * (a + c + root));
  const double small = std::sqrt(std::max(0.0, 0.5 * (a + c - root)));
  if (!(small > 0.0)) return std::numeric_limits<double>::infinity();
  return std::max(big, 1.0 / small);
}

double chart_radius(const Mesh& mesh, const ClusterOptions& options) {
  const double fraction =
      options.max_chart_radius > 0.0 ? options.max_chart_radius : ClusterOptions{}.max_chart_radius;
  return fraction * std::sqrt(mesh::total_area(mesh));
}

Clustering cluster(const Mesh& mesh, const ClusterOptions& options) {
  check_options(options);
  if (mesh.num_faces() == 0) return {};
  return mesh::in_arena(options.threads, [&] {
    // The growth walks faces by adjacency: on a copy in spatial order it reads nearby memory
    // whatever the file's order (a shuffled horse took 1.8 times as long), and the result no
    // longer depends on that order. It is carried back to the input's numbering.
    const mesh::detail::Renumbered r =
        mesh::detail::renumber(mesh, mesh::detail::spatial_order(mesh), true);
    Driver driver(r.mesh, options);
    return detail::carry(r.mesh, driver.run(), mesh, r.face_source, r.vertex_source);
  });
}

}  // namespace rectatlas::cluster
