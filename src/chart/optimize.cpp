#include <rectatlas/chart/embed.h>
#include <rectatlas/chart/optimize.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/stopwatch.h>

#include <tbb/task_arena.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include <rectatlas/mesh/parallel.h>
#include "chart/cut_surface.h"
#include "chart/loop_walk.h"

namespace rectatlas::chart {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The rectangle side holding loop offset o: the direction a point on it moves as o grows, and
// the loop offsets [lo, hi] of its ends.
struct Side {
  Vec2 direction;
  double lo, hi;
};

Side side_at(double o, std::int64_t w, std::int64_t h) {
  const double width = static_cast<double>(w), height = static_cast<double>(h);
  if (o < width) return {{1.0, 0.0}, 0.0, width};
  if (o < width + height) return {{0.0, 1.0}, width, width + height};
  if (o < 2.0 * width + height) return {{-1.0, 0.0}, width + height, 2.0 * width + height};
  return {{0.0, -1.0}, 2.0 * width + height, 2.0 * (width + height)};
}

// A border vertex that slides: node a in chart_a at loop offset offset_a; its copy across the
// segment (node b, or none on the mesh boundary) sits at loop offset sum − offset_a in chart_b,
// `sum` being an integer, so both offsets from the segment's ends stay equal (invariant 3).
struct Slider {
  Index a = kInvalidIndex, b = kInvalidIndex;
  Index chart_a = kInvalidIndex, chart_b = kInvalidIndex;
  double offset_a = 0.0;
  double sum = 0.0;
};

// An energy with its gradient and Hessian in one node's UV position.
struct Quadratic {
  double e = 0.0;
  Vec2 g = Vec2::Zero();
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
};

class Problem {
 public:
  Problem(const Mesh& mesh, const detail::CutSurface& cut, std::vector<Vec2>& uv, double min_area)
      : cut_(cut), uv_(uv), min_area_(min_area), p_(mesh.num_faces()), area3_(mesh.num_faces()) {
    for (Face f : mesh.faces()) {
      const auto vs = mesh.vertices(f);
      const std::array<Vec3, 3> p = {mesh.position(vs[0]), mesh.position(vs[1]),
                                     mesh.position(vs[2])};
      area3_[f.idx()] = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
      p_[f.idx()] = planar(p);
    }
  }

  // A₃ L2² of face f with the current node positions (Sander et al. 2001; docs/architecture.md,
  // invariant 5): L2² = |M|² / (8 A²) with M = Σ pᵢ eᵢᵀ, eᵢ the UV edge opposite corner i. +inf
  // below min_area.
  double face_energy(Index f) const {
    const Vec2& q0 = q(f, 0);
    const Vec2& q1 = q(f, 1);
    const Vec2& q2 = q(f, 2);
    const double area = 0.5 * mesh::cross2(q1 - q0, q2 - q0);
    if (!(area > min_area_)) return kInf;
    const auto& p = p_[f];
    const Eigen::Matrix2d m =
        p[0] * (q2 - q1).transpose() + p[1] * (q0 - q2).transpose() + p[2] * (q1 - q0).transpose();
    return surface_area(f) * m.squaredNorm() / (8.0 * area * area);
  }

  // A₃ L2² of face f and its gradient and Hessian in q_k. M = u q_kᵀ + C with u = p_{k+1} −
  // p_{k+2}, so N = |M|² is quadratic and the UV area A affine in q_k: the energy is c N / A².
  // All zero where the face is degenerate, the energy then +inf.
  Quadratic face_quadratic(Index f, int k) const {
    const int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
    const Vec2& qk = q(f, k);
    const Vec2& q1 = q(f, i1);
    const Vec2& q2 = q(f, i2);
    const double area = 0.5 * mesh::cross2(q1 - qk, q2 - qk);
    if (!(area > min_area_)) return {kInf, Vec2::Zero(), Eigen::Matrix2d::Zero()};
    const auto& p = p_[f];
    const Vec2 u = p[i1] - p[i2];
    const Eigen::Matrix2d m = p[0] * (q(f, 2) - q(f, 1)).transpose() +
                              p[1] * (q(f, 0) - q(f, 2)).transpose() +
                              p[2] * (q(f, 1) - q(f, 0)).transpose();
    const double n = m.squaredNorm();
    const Vec2 gn = 2.0 * m.transpose() * u;
    const Vec2 ga = 0.5 * Vec2((q1 - q2).y(), (q2 - q1).x());
    const double c = surface_area(f) / 8.0, ia = 1.0 / area, ia2 = ia * ia;
    Quadratic r;
    r.e = c * ia2 * n;
    r.g = c * ia2 * (gn - 2.0 * n * ia * ga);
    r.h = c * ia2 *
          (2.0 * u.squaredNorm() * Eigen::Matrix2d::Identity() -
           2.0 * ia * (gn * ga.transpose() + ga * gn.transpose()) +
           6.0 * n * ia2 * ga * ga.transpose());
    return r;
  }

  double node_energy(Index n) const {
    double e = 0.0;
    for (Index i = cut_.node_start[n]; i < cut_.node_start[n + 1]; ++i)
      e += face_energy(cut_.node_corners[i] / 3);
    return e;
  }
  Quadratic node_quadratic(Index n) const {
    Quadratic r;
    for (Index i = cut_.node_start[n]; i < cut_.node_start[n + 1]; ++i) {
      const Index c = cut_.node_corners[i];
      const Quadratic fq = face_quadratic(c / 3, static_cast<int>(c % 3));
      r.e += fq.e;
      r.g += fq.g;
      r.h += fq.h;
    }
    return r;
  }
  // Shortest UV edge from node n to a neighbour.
  double shortest_edge(Index n) const {
    double s = kInf;
    for (Index i = cut_.node_start[n]; i < cut_.node_start[n + 1]; ++i) {
      const Index c = cut_.node_corners[i], f = c / 3, k = c % 3;
      s = std::min({s, (q(f, (k + 1) % 3) - uv_[n]).norm(), (q(f, (k + 2) % 3) - uv_[n]).norm()});
    }
    return s;
  }
  // Summed in blocks of a fixed size, and the blocks in order: the same sum for every thread
  // count.
  double total_energy() const {
    constexpr std::size_t kBlock = 4096;
    std::vector<double> block((p_.size() + kBlock - 1) / kBlock, 0.0);
    mesh::parallel_for(block.size(), 1, [&](std::size_t b) {
      const std::size_t end = std::min(p_.size(), (b + 1) * kBlock);
      for (std::size_t f = b * kBlock; f < end; ++f) block[b] += face_energy(static_cast<Index>(f));
    });
    double e = 0.0;
    for (double x : block) e += x;
    return e;
  }
  Vec2& uv(Index n) { return uv_[n]; }

 private:
  // The corners of a triangle in a frame of its own plane: |M| only depends on their distances,
  // and 2 × 2 products are cheaper than 3 × 2 ones.
  static std::array<Vec2, 3> planar(const std::array<Vec3, 3>& p) {
    const Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double l1 = e1.norm();
    if (!(l1 > 0.0)) return {Vec2::Zero(), Vec2::Zero(), Vec2(e2.norm(), 0.0)};
    const double x = e2.dot(e1) / l1;
    return {Vec2::Zero(), Vec2(l1, 0.0), Vec2(x, (e2 - x / l1 * e1).norm())};
  }

  const Vec2& q(Index f, int k) const { return uv_[cut_.corner_node[3 * f + k]]; }
  double surface_area(Index f) const { return area3_[f]; }

  const detail::CutSurface& cut_;
  std::vector<Vec2>& uv_;
  double min_area_;
  std::vector<std::array<Vec2, 3>> p_;  // per face, its corners in its plane
  std::vector<double> area3_;
};

constexpr int kBacktracks = 8;

// Newton step −H⁻¹g where H is positive definite, else the steepest descent step as long as the
// curvature along −g suggests (half the shortest edge when that is not positive either).
Vec2 descent_step(const Problem& pb, Index n, const Quadratic& qd) {
  const Eigen::Matrix2d& h = qd.h;
  const double det = h.determinant();
  if (h(0, 0) > 0.0 && det > 0.0) {
    Vec2 step =
        -Vec2(h(1, 1) * qd.g.x() - h(0, 1) * qd.g.y(), h(0, 0) * qd.g.y() - h(1, 0) * qd.g.x()) /
        det;
    if (step.allFinite()) return step;
  }
  const double gn = qd.g.norm();
  const double curvature = qd.g.dot(h * qd.g) / (gn * gn);
  const double edge = pb.shortest_edge(n);
  const double length = curvature > 0.0 ? std::min(gn / curvature, edge) : 0.5 * edge;
  return -qd.g / gn * length;
}

// One over-relaxed Newton step with backtracking for an interior node; true when it moved. The
// UV areas are affine along the step, so a face positive at both ends never flipped in between.
bool move_interior(Problem& pb, Index n, double omega) {
  const Quadratic qd = pb.node_quadratic(n);
  const double gn = qd.g.norm();
  if (!(gn > 0.0) || !std::isfinite(gn) || !std::isfinite(qd.e) || !qd.h.allFinite()) return false;
  const Vec2 x0 = pb.uv(n);
  Vec2 step = omega * descent_step(pb, n, qd);
  for (int t = 0; t < kBacktracks; ++t, step *= 0.5) {
    pb.uv(n) = x0 + step;
    if (pb.node_energy(n) < qd.e) return true;
  }
  pb.uv(n) = x0;
  return false;
}

// Moves the border sliders, each with its copy across the border.
class BorderMover {
 public:
  BorderMover(Problem& pb, const std::vector<ChartRectangle>& rectangles, double omega)
      : pb_(pb), rectangles_(rectangles), omega_(omega) {}

  void place(const Slider& sl, double oa) {
    const ChartRectangle& ra = rectangles_[sl.chart_a];
    pb_.uv(sl.a) = rectangle_point(oa, ra.width, ra.height);
    if (sl.b != kInvalidIndex) {
      const ChartRectangle& rb = rectangles_[sl.chart_b];
      pb_.uv(sl.b) = rectangle_point(sl.sum - oa, rb.width, rb.height);
    }
  }

  // One over-relaxed Newton step along the side, with backtracking; true when it moved. The
  // step keeps both nodes on their sides (whose ends are fixed nodes), where every face around
  // them changes area affinely, so the check at the end of the step rules out a flip.
  bool slide(Slider& sl) {
    const ChartRectangle& ra = rectangles_[sl.chart_a];
    const Quadratic qa = pb_.node_quadratic(sl.a);
    const Side sa = side_at(sl.offset_a, ra.width, ra.height);
    const Vec2& da = sa.direction;
    double e0 = qa.e, slope = qa.g.dot(da), curvature = da.dot(qa.h * da);
    double lo = sa.lo, hi = sa.hi;
    if (sl.b != kInvalidIndex) {
      // The copy moves by the opposite loop offset.
      const ChartRectangle& rb = rectangles_[sl.chart_b];
      const Quadratic qb = pb_.node_quadratic(sl.b);
      const double ob = sl.sum - sl.offset_a;
      const Side sb = side_at(ob, rb.width, rb.height);
      const Vec2& db = sb.direction;
      e0 += qb.e;
      slope -= qb.g.dot(db);
      curvature += db.dot(qb.h * db);
      lo = std::max(lo, sl.sum - sb.hi);
      hi = std::min(hi, sl.sum - sb.lo);
    }
    if (!(std::abs(slope) > 0.0) || !std::isfinite(slope) || !std::isfinite(e0)) return false;
    // Without positive curvature, head for the end of the room downhill and backtrack.
    const double downhill = slope > 0.0 ? lo - sl.offset_a : hi - sl.offset_a;
    double step = curvature > 0.0
                      ? std::clamp(-omega_ * slope / curvature, lo - sl.offset_a, hi - sl.offset_a)
                      : downhill;
    for (int t = 0; t < kBacktracks; ++t, step *= 0.5) {
      place(sl, sl.offset_a + step);
      if (energy(sl) < e0) {
        sl.offset_a += step;
        return true;
      }
    }
    place(sl, sl.offset_a);
    return false;
  }

 private:
  double energy(const Slider& sl) const {
    return pb_.node_energy(sl.a) + (sl.b != kInvalidIndex ? pb_.node_energy(sl.b) : 0.0);
  }

  Problem& pb_;
  const std::vector<ChartRectangle>& rectangles_;
  double omega_;
};

// Groups the sliders so that no two in a group share a face: their moves then read and write
// disjoint one-rings, and a group runs in parallel with the result of running it in order.
// Greedy colouring in slider order, so the groups do not depend on the threads.
std::vector<std::vector<std::size_t>> independent_groups(const detail::CutSurface& cut,
                                                         const std::vector<Slider>& sliders) {
  std::vector<std::size_t> node_slider(cut.num_nodes(), sliders.size());
  for (std::size_t i = 0; i < sliders.size(); ++i) {
    node_slider[sliders[i].a] = i;
    if (sliders[i].b != kInvalidIndex) node_slider[sliders[i].b] = i;
  }
  std::vector<std::size_t> group_of(sliders.size(), 0);
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> taken_for;  // per group, the last slider that found it taken
  for (std::size_t i = 0; i < sliders.size(); ++i) {
    for (const Index n : {sliders[i].a, sliders[i].b}) {
      if (n == kInvalidIndex) continue;
      for (Index c = cut.node_start[n]; c < cut.node_start[n + 1]; ++c) {
        const Index f = cut.node_corners[c] / 3;
        for (Index k = 0; k < 3; ++k) {
          const std::size_t j = node_slider[cut.corner_node[3 * f + k]];
          if (j < i) taken_for[group_of[j]] = i;
        }
      }
    }
    std::size_t g = 0;
    while (g < groups.size() && taken_for[g] == i) ++g;
    if (g == groups.size()) {
      groups.emplace_back();
      taken_for.push_back(sliders.size());
    }
    group_of[i] = g;
    groups[g].push_back(i);
  }
  return groups;
}

}  // namespace

StretchOptimizationResult optimize_stretch(const Mesh& mesh, const cluster::Clustering& clustering,
                                           const Borders& borders,
                                           const std::vector<ChartRectangle>& rectangles,
                                           std::vector<std::array<Vec2, 3>>& corner_uv,
                                           const StretchOptimizationOptions& options) {
  const mesh::Stopwatch start;
  if (corner_uv.size() != mesh.num_faces() || rectangles.size() != borders.loops.size() ||
      clustering.face_cluster.size() != mesh.num_faces())
    throw UsageError("optimize_stretch: sizes of the mesh, clustering, rectangles and UVs differ");
  if (options.sweeps < 0 || options.threads < 0 || !(options.min_area >= 0.0))
    throw UsageError("optimize_stretch: sweeps, threads and min_area must be >= 0");
  if (!(options.over_relaxation > 0.0 && options.over_relaxation < 2.0))
    throw UsageError("optimize_stretch: over_relaxation must be in (0, 2)");
  StretchOptimizationResult out;
  tbb::task_arena arena(mesh::arena_threads(options.threads));
  detail::CutSurface cut;
  arena.execute([&] { cut = detail::build_cut_surface(mesh, clustering); });
  std::vector<Vec2> uv(cut.num_nodes());
  for (Index c = 0; c < cut.corner_node.size(); ++c)
    uv[cut.corner_node[c]] = corner_uv[c / 3][c % 3];

  // Node roles: on a loop at a segment end (fixed, corner), inside a segment (slides), interior.
  std::vector<std::uint8_t> on_loop(cut.num_nodes(), 0);
  std::vector<double> offset(cut.num_nodes(), 0.0);
  for (Index k = 0; k < borders.loops.size(); ++k)
    for (const detail::Position& x : detail::positions(mesh, borders, k)) {
      const Index n = cut.node_leaving(mesh, x.out);
      on_loop[n] = 1;
      offset[n] = x.offset;
    }
  std::vector<Slider> sliders;
  for (const Segment& s : borders.segments)
    for (std::size_t j = 1; j < s.halfedges.size(); ++j) {
      Slider sl;
      sl.a = cut.node_leaving(mesh, s.halfedges[j]);
      sl.chart_a = s.chart;
      sl.offset_a = offset[sl.a];
      if (s.other_chart != kInvalidIndex) {
        sl.b = cut.node_leaving(mesh, mesh.opposite(s.halfedges[j - 1]));
        sl.chart_b = s.other_chart;
        sl.sum = std::round(offset[sl.a] + offset[sl.b]);
      }
      sliders.push_back(sl);
    }
  std::vector<std::vector<Index>> interior(borders.loops.size());
  for (Index n = 0; n < cut.num_nodes(); ++n)
    if (on_loop[n] == 0) interior[cut.node_chart[n]].push_back(n);

  Problem pb(mesh, cut, uv, options.min_area);
  BorderMover border(pb, rectangles, options.over_relaxation);
  // Copies across a border take the exact mirrored offset from the start.
  for (const Slider& sl : sliders) border.place(sl, sl.offset_a);

  const std::vector<std::vector<std::size_t>> groups = independent_groups(cut, sliders);
  std::vector<std::uint8_t> slid(sliders.size(), 0);
  out.energy_before = arena.execute([&] { return pb.total_energy(); });
  double energy = out.energy_before;
  std::vector<std::size_t> moved(interior.size());
  const double omega = options.over_relaxation;
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    std::fill(moved.begin(), moved.end(), 0);
    arena.execute([&] {
      mesh::parallel_for(interior.size(), 1, [&](std::size_t k) {
        for (Index n : interior[k]) moved[k] += move_interior(pb, n, omega) ? 1 : 0;
      });
    });
    for (std::size_t m : moved) out.moves += m;
    if (options.move_border)
      arena.execute([&] {
        for (const std::vector<std::size_t>& group : groups)
          mesh::parallel_for(group.size(), 64, [&](std::size_t i) {
            slid[group[i]] = border.slide(sliders[group[i]]) ? 1 : 0;
          });
      });
    for (std::uint8_t s : slid) out.moves += s;
    ++out.sweeps;
    const double now = arena.execute([&] { return pb.total_energy(); });
    const bool done = !(energy - now > options.min_relative_gain * energy);
    energy = now;
    if (done) break;
  }
  out.energy_after = energy;
  for (Index c = 0; c < cut.corner_node.size(); ++c)
    corner_uv[c / 3][c % 3] = uv[cut.corner_node[c]];
  out.seconds = start.seconds();
  return out;
}

}  // namespace rectatlas::chart
