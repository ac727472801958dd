#include <rectatlas/chart_embed.h>
#include <rectatlas/chart_optimize.h>
#include <rectatlas/error.h>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "chart/cut_surface.h"
#include "chart/loop_walk.h"

namespace rectatlas::chart {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Direction in which a point moves along the rectangle side holding loop offset o when o grows.
Vec2 side_direction(double o, std::int64_t w, std::int64_t h) {
  const double W = static_cast<double>(w), H = static_cast<double>(h);
  if (o < W) return {1.0, 0.0};
  if (o < W + H) return {0.0, 1.0};
  if (o < 2.0 * W + H) return {-1.0, 0.0};
  return {0.0, -1.0};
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

class Problem {
 public:
  Problem(const Mesh& mesh, const detail::CutSurface& cut, std::vector<Vec2>& uv, double min_area)
      : cut_(cut), uv_(uv), min_area_(min_area), p_(mesh.num_faces()), area3_(mesh.num_faces()) {
    for (Face f : mesh.faces()) {
      const auto vs = mesh.vertices(f);
      auto& p = p_[f.idx()];
      for (int j = 0; j < 3; ++j) p[j] = mesh.position(vs[j]);
      area3_[f.idx()] = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    }
  }

  // A₃ L2² of face f with the current node positions (Sander et al. 2001; DESIGN.md formulas):
  // L2² = |M|² / (8 A²) with M = Σ pᵢ eᵢᵀ, eᵢ the UV edge opposite corner i. +inf below min_area.
  double face_energy(Index f) const {
    const Vec2& q0 = q(f, 0);
    const Vec2& q1 = q(f, 1);
    const Vec2& q2 = q(f, 2);
    const double area = 0.5 * cross(q1 - q0, q2 - q0);
    if (!(area > min_area_)) return kInf;
    const auto& p = p_[f];
    const Eigen::Matrix<double, 3, 2> m =
        p[0] * (q2 - q1).transpose() + p[1] * (q0 - q2).transpose() + p[2] * (q1 - q0).transpose();
    return surface_area(f) * m.squaredNorm() / (8.0 * area * area);
  }

  // ∂(A₃ L2²)/∂q_k of face f (0 where the face is degenerate).
  Vec2 face_gradient(Index f, int k) const {
    const int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
    const Vec2& qk = q(f, k);
    const Vec2& q1 = q(f, i1);
    const Vec2& q2 = q(f, i2);
    const double area = 0.5 * cross(q1 - qk, q2 - qk);
    if (!(area > min_area_)) return Vec2::Zero();
    const auto& p = p_[f];
    const Vec2& a = q(f, 0);
    const Vec2& b = q(f, 1);
    const Vec2& c = q(f, 2);
    const Eigen::Matrix<double, 3, 2> m =
        p[0] * (c - b).transpose() + p[1] * (a - c).transpose() + p[2] * (b - a).transpose();
    const Vec2 d_m2 = 2.0 * m.transpose() * (p[i1] - p[i2]);
    const Vec2 d_area = 0.5 * Vec2((q1 - q2).y(), (q2 - q1).x());
    return surface_area(f) / 8.0 *
           (d_m2 / (area * area) - 2.0 * m.squaredNorm() / (area * area * area) * d_area);
  }

  double node_energy(Index n) const {
    double e = 0.0;
    for (Index i = cut_.node_start[n]; i < cut_.node_start[n + 1]; ++i)
      e += face_energy(cut_.node_corners[i] / 3);
    return e;
  }
  Vec2 node_gradient(Index n) const {
    Vec2 g = Vec2::Zero();
    for (Index i = cut_.node_start[n]; i < cut_.node_start[n + 1]; ++i) {
      const Index c = cut_.node_corners[i];
      g += face_gradient(c / 3, static_cast<int>(c % 3));
    }
    return g;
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
  double total_energy() const {
    double e = 0.0;
    for (Index f = 0; f < p_.size(); ++f) e += face_energy(f);
    return e;
  }
  Vec2& uv(Index n) { return uv_[n]; }

 private:
  const Vec2& q(Index f, int k) const { return uv_[cut_.corner_node[3 * f + k]]; }
  double surface_area(Index f) const { return area3_[f]; }

  const detail::CutSurface& cut_;
  std::vector<Vec2>& uv_;
  double min_area_;
  std::vector<std::array<Vec3, 3>> p_;
  std::vector<double> area3_;
};

constexpr int kBacktracks = 8;

// One gradient step with backtracking for an interior node; true when it moved.
bool move_interior(Problem& pb, Index n) {
  const Vec2 g = pb.node_gradient(n);
  const double gn = g.norm();
  if (!(gn > 0.0) || !std::isfinite(gn)) return false;
  const double e0 = pb.node_energy(n);
  const Vec2 x0 = pb.uv(n);
  Vec2 step = -g / gn * (0.5 * pb.shortest_edge(n));
  for (int t = 0; t < kBacktracks; ++t, step *= 0.5) {
    pb.uv(n) = x0 + step;
    if (pb.node_energy(n) < e0) return true;
  }
  pb.uv(n) = x0;
  return false;
}

}  // namespace

StretchOptimizationResult optimize_stretch(const Mesh& mesh, const cluster::Clustering& clustering,
                                           const Borders& borders,
                                           const std::vector<ChartRectangle>& rectangles,
                                           std::vector<std::array<Vec2, 3>>& corner_uv,
                                           const StretchOptimizationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (corner_uv.size() != mesh.num_faces() || rectangles.size() != borders.loops.size() ||
      clustering.face_cluster.size() != mesh.num_faces())
    throw UsageError("optimize_stretch: sizes of the mesh, clustering, rectangles and UVs differ");
  if (options.sweeps < 0 || options.threads < 0 || !(options.min_area >= 0.0))
    throw UsageError("optimize_stretch: sweeps, threads and min_area must be >= 0");
  StretchOptimizationResult out;
  const detail::CutSurface cut = detail::build_cut_surface(mesh, clustering);
  std::vector<Vec2> uv(cut.num_nodes());
  for (Index c = 0; c < cut.corner_node.size(); ++c) uv[cut.corner_node[c]] = corner_uv[c / 3][c % 3];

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
  const auto place = [&](const Slider& sl, double oa) {
    const ChartRectangle& ra = rectangles[sl.chart_a];
    pb.uv(sl.a) = rectangle_point(oa, ra.width, ra.height);
    if (sl.b != kInvalidIndex) {
      const ChartRectangle& rb = rectangles[sl.chart_b];
      pb.uv(sl.b) = rectangle_point(sl.sum - oa, rb.width, rb.height);
    }
  };
  const auto slider_energy = [&](const Slider& sl) {
    return pb.node_energy(sl.a) + (sl.b != kInvalidIndex ? pb.node_energy(sl.b) : 0.0);
  };
  // Copies across a border take the exact mirrored offset from the start.
  for (const Slider& sl : sliders) place(sl, sl.offset_a);

  out.energy_before = pb.total_energy();
  double energy = out.energy_before;
  std::vector<std::size_t> moved(interior.size());
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    std::fill(moved.begin(), moved.end(), 0);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, interior.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t k = r.begin(); k != r.end(); ++k)
                            for (Index n : interior[k]) moved[k] += move_interior(pb, n) ? 1 : 0;
                        });
    });
    for (std::size_t m : moved) out.moves += m;
    if (options.move_border) {
      for (Slider& sl : sliders) {
        const ChartRectangle& ra = rectangles[sl.chart_a];
        double slope = pb.node_gradient(sl.a).dot(side_direction(sl.offset_a, ra.width, ra.height));
        double reach = pb.shortest_edge(sl.a);
        if (sl.b != kInvalidIndex) {
          const ChartRectangle& rb = rectangles[sl.chart_b];
          slope -= pb.node_gradient(sl.b).dot(
              side_direction(sl.sum - sl.offset_a, rb.width, rb.height));
          reach = std::min(reach, pb.shortest_edge(sl.b));
        }
        if (!(std::abs(slope) > 0.0) || !std::isfinite(slope)) continue;
        const double e0 = slider_energy(sl);
        double step = (slope > 0.0 ? -0.5 : 0.5) * reach;
        bool ok = false;
        for (int t = 0; t < kBacktracks && !ok; ++t, step *= 0.5) {
          place(sl, sl.offset_a + step);
          if (slider_energy(sl) < e0) {
            sl.offset_a += step;
            ok = true;
          }
        }
        if (!ok) place(sl, sl.offset_a);
        out.moves += ok ? 1 : 0;
      }
    }
    ++out.sweeps;
    const double now = pb.total_energy();
    const bool done = !(energy - now > options.min_relative_gain * energy);
    energy = now;
    if (done) break;
  }
  out.energy_after = energy;
  for (Index c = 0; c < cut.corner_node.size(); ++c) corner_uv[c / 3][c % 3] = uv[cut.corner_node[c]];
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace rectatlas::chart
