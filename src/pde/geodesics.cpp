// Fast marching over the surface samples of the chart grids (include/rectatlas/pde/geodesics.h).

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/geodesics.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "geodesic_support.h"

namespace rectatlas::pde {

namespace detail {

SampleCopies sample_copies(const HaloPlan& plan) {
  SampleCopies c;
  const std::size_t n = plan.owner_slot.size();
  c.start.assign(n + 1, 1);
  c.start[0] = 0;
  for (std::size_t d = 0; d < plan.sync_dst.size(); ++d)
    ++c.start[plan.sample_of_slot[plan.sync_src[d]] + 1];
  for (std::size_t p = 0; p < n; ++p) c.start[p + 1] += c.start[p];
  c.slot.resize(c.start[n]);
  std::vector<std::size_t> next(c.start.begin(), c.start.end() - 1);
  for (std::size_t p = 0; p < n; ++p) c.slot[next[p]++] = plan.owner_slot[p];
  for (std::size_t d = 0; d < plan.sync_dst.size(); ++d)
    c.slot[next[plan.sample_of_slot[plan.sync_src[d]]]++] = plan.sync_dst[d];
  return c;
}

Located locate(const ChartGrids& g, const chart::ChartSet& charts, const GeodesicSource& s,
               const char* what) {
  const Mesh& mesh = charts.mesh;
  atlas::SurfacePoint p = s.point;
  if (s.vertex != kInvalidIndex) {
    if (s.vertex >= mesh.num_vertices())
      throw UsageError(fmt::format("{}: vertex {} out of range (the mesh has {})", what, s.vertex,
                                   mesh.num_vertices()));
    p.face = kInvalidIndex;
    mesh.for_each_outgoing(Vertex(s.vertex), [&](Halfedge h) {
      const Face f = mesh.face(h);
      if (p.face == kInvalidIndex && f.is_valid()) p.face = f.idx();
    });
    if (p.face == kInvalidIndex)
      throw UsageError(fmt::format("{}: vertex {} is on no face", what, s.vertex));
    p.weights = {0.0, 0.0, 0.0};
    p.weights[static_cast<std::size_t>(mesh.corner_index(Face(p.face), Vertex(s.vertex)))] = 1.0;
  } else {
    if (p.face >= mesh.num_faces())
      throw UsageError(fmt::format("{}: face {} out of range (the mesh has {})", what, p.face,
                                   mesh.num_faces()));
    const double sum = p.weights[0] + p.weights[1] + p.weights[2];
    if (!std::isfinite(sum) || !(sum > 0.0) ||
        std::any_of(p.weights.begin(), p.weights.end(), [](double w) { return !(w >= 0.0); }))
      throw UsageError(
          fmt::format("{}: barycentric weights ({}, {}, {}) are not a point of face {}", what,
                      p.weights[0], p.weights[1], p.weights[2], p.face));
    for (double& w : p.weights) w /= sum;
  }
  Located out;
  const auto v = mesh.vertices(Face(p.face));
  out.chart = charts.clustering.face_cluster[p.face];
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  out.point = Eigen::Vector3d::Zero();
  for (std::size_t c = 0; c < 3; ++c) {
    uv += p.weights[c] * charts.corner_uv[p.face][c];
    out.point += p.weights[c] * mesh.position(v[c]);
  }
  const chart::ChartRectangle& r = g.topology.rectangles[out.chart];
  out.uv = {std::clamp(uv.x(), 0.0, static_cast<double>(r.width)),
            std::clamp(uv.y(), 0.0, static_cast<double>(r.height))};
  const auto i = static_cast<std::int64_t>(std::lround(out.uv.x()));
  const auto j = static_cast<std::int64_t>(std::lround(out.uv.y()));
  out.sample = g.topology.sample_of_local[g.topology.local(out.chart, i, j)];
  return out;
}

}  // namespace detail

namespace {

using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The distance at c from a point source in the plane of triangle (a, b, c) that is da from a
// and db from b, when the straight line from it to c crosses the edge ab (the front reaches c
// through the triangle); otherwise the shorter way along an edge. The source is the circles'
// intersection on the far side of ab (Novotni & Klein 2002), so a planar point source's front is
// reproduced exactly from exact neighbours, curvature of the front included — which the
// plane-wave update of Kimmel & Sethian is not.
double triangle_update(const Vector3d& xc, const Vector3d& xa, double da, const Vector3d& xb,
                       double db) {
  const Vector3d e = xb - xa, w = xc - xa;
  const double edge_a = w.norm(), edge_b = (xc - xb).norm();
  const double along_edge = std::min(da + edge_a, db + edge_b);
  const double l2 = e.squaredNorm();
  if (!(da < kInf && db < kInf) || !(l2 > 0.0)) return along_edge;
  const double l = std::sqrt(l2);
  const double cx = w.dot(e) / l;
  const double cy = std::sqrt(std::max(w.squaredNorm() - cx * cx, 0.0));
  if (!(cy > 1e-9 * l)) return along_edge;
  const double sx = (da * da - db * db + l2) / (2.0 * l);
  const double sy2 = da * da - sx * sx;
  if (!(sy2 >= 0.0)) return along_edge;
  const double sy = -std::sqrt(sy2);
  // Where the line from the source to c crosses y = 0.
  const double t = -sy / (cy - sy);
  const double x = sx + t * (cx - sx);
  if (!(x >= 0.0 && x <= l)) return along_edge;
  return std::min(std::hypot(cx - sx, cy - sy), along_edge);
}

struct Entry {
  double d;
  std::size_t sample;
};
// A min-heap on (distance, sample id): ties broken by id, so the order is fixed.
bool later(const Entry& x, const Entry& y) {
  return x.d > y.d || (x.d == y.d && x.sample > y.sample);
}

class March {
 public:
  March(const ChartGrids& g, const detail::SampleCopies& copies)
      : g_(g),
        l_(*g.layout),
        copies_(copies),
        d_(g.topology.num_samples(), kInf),
        done_(g.topology.num_samples(), 0),
        source_(g.topology.num_samples(), 0) {}

  void seed(std::size_t sample, double d, std::uint32_t source) {
    if (d < d_[sample]) {
      d_[sample] = d;
      source_[sample] = source;
      heap_.push_back({d, sample});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }

  void run(double max_distance) {
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const Entry e = heap_.back();
      heap_.pop_back();
      if (done_[e.sample] || e.d != d_[e.sample]) continue;
      if (e.d > max_distance) {
        d_[e.sample] = kInf;
        continue;
      }
      done_[e.sample] = 1;
      accept(e.sample);
    }
    for (std::size_t p = 0; p < d_.size(); ++p)
      if (!done_[p]) d_[p] = kInf;
  }

  std::vector<double> take() { return std::move(d_); }
  std::size_t updates() const { return updates_; }

 private:
  // The triangles of the cells at every copy of q: for each, updates its corners not yet done
  // from q and the third corner.
  void accept(std::size_t q) {
    const std::vector<std::size_t>& id = g_.halo.sample_of_slot;
    const double dq = d_[q];
    for (std::size_t c = copies_.start[q]; c < copies_.start[q + 1]; ++c) {
      const std::size_t slot = copies_.slot[c];
      const auto [k, i, j] = detail::slot_texel(l_, slot);
      for (int cj = -1; cj <= 0; ++cj)
        for (int ci = -1; ci <= 0; ++ci) {
          const std::int64_t x = i + ci, y = j + cj;
          if (x < 0 || y < 0 || x >= l_.width[k] || y >= l_.height[k]) continue;
          const std::array<std::size_t, 4> s{l_.index(k, x, y), l_.index(k, x + 1, y),
                                             l_.index(k, x, y + 1), l_.index(k, x + 1, y + 1)};
          // The other two corners of the three triangles at each corner, of the four of both
          // splittings (00-10-11, 00-11-01, 00-10-01, 10-11-01).
          static constexpr int kPairs[4][3][2] = {{{1, 3}, {3, 2}, {1, 2}},
                                                  {{3, 0}, {0, 2}, {3, 2}},
                                                  {{0, 1}, {3, 0}, {1, 3}},
                                                  {{0, 1}, {2, 0}, {1, 2}}};
          const int me = (-ci) + 2 * (-cj);  // q's corner in this cell
          for (const auto& pair : kPairs[me]) {
            const std::size_t a = s[static_cast<std::size_t>(pair[0])];
            const std::size_t b = s[static_cast<std::size_t>(pair[1])];
            update(id[a], a, dq, slot, id[b], b);
            update(id[b], b, dq, slot, id[a], a);
          }
        }
    }
  }

  // Sample c (at slot sc) from q (at slot sq, done, at distance dq) and e (at slot se, maybe not
  // done).
  void update(std::size_t c, std::size_t sc, double dq, std::size_t sq, std::size_t e,
              std::size_t se) {
    if (done_[c]) return;
    ++updates_;
    const Vector3d* x = g_.positions.values.data();
    // Two fronts' distances are no one point source's: where they meet, only the edges count.
    const std::uint32_t from = source_[g_.halo.sample_of_slot[sq]];
    const double de = done_[e] && source_[e] == from ? d_[e] : kInf;
    seed(c, triangle_update(x[sc], x[sq], dq, x[se], de), from);
  }

  const ChartGrids& g_;
  const GridLayout& l_;
  const detail::SampleCopies& copies_;
  std::vector<double> d_;
  std::vector<std::uint8_t> done_;
  std::vector<std::uint32_t> source_;  // the source whose front set each sample's distance
  std::vector<Entry> heap_;
  std::size_t updates_ = 0;
};

// The samples within `rings` rings of `start` (through the cells at their copies), breadth first,
// sorted; `beyond` gets the ring after them.
std::vector<std::size_t> rings_around(const ChartGrids& g, const detail::SampleCopies& copies,
                                      std::size_t start, int rings,
                                      std::vector<std::size_t>& beyond) {
  const GridLayout& l = *g.layout;
  std::vector<std::size_t> out{start}, frontier{start}, next;
  for (int r = 0; r <= rings; ++r) {
    next.clear();
    for (std::size_t p : frontier)
      for (std::size_t c = copies.start[p]; c < copies.start[p + 1]; ++c) {
        const auto [k, i, j] = detail::slot_texel(l, copies.slot[c]);
        for (std::int64_t y = std::max<std::int64_t>(j - 1, 0); y <= std::min(j + 1, l.height[k]);
             ++y)
          for (std::int64_t x = std::max<std::int64_t>(i - 1, 0); x <= std::min(i + 1, l.width[k]);
               ++x)
            next.push_back(g.halo.sample_of_slot[l.index(k, x, y)]);
      }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    frontier.clear();
    for (std::size_t p : next)
      if (!std::binary_search(out.begin(), out.end(), p)) frontier.push_back(p);
    if (r == rings) {
      beyond = frontier;
      break;
    }
    out.insert(out.end(), frontier.begin(), frontier.end());
    std::sort(out.begin(), out.end());
  }
  return out;
}

}  // namespace

GeodesicResult geodesic_distance(const ChartGrids& g, const chart::ChartSet& charts,
                                 std::span<const GeodesicSource> sources,
                                 const GeodesicOptions& options) {
  const mesh::Stopwatch clock;
  if (sources.empty()) throw UsageError("geodesic distance: no source");
  if (options.exact_rings < 0 || options.exact_rings > 16)
    throw UsageError(
        fmt::format("geodesic distance: exact_rings {} outside 0 … 16", options.exact_rings));
  if (std::isnan(options.max_distance) || !(options.max_distance >= 0.0))
    throw UsageError(
        fmt::format("geodesic distance: max_distance {} is not ≥ 0", options.max_distance));
  if (g.topology.num_charts() != charts.rectangles.size())
    throw UsageError("geodesic distance: the grids are not of this chart set");
  GeodesicResult out;
  const detail::SampleCopies copies = detail::sample_copies(g.halo);
  March march(g, copies);
  for (std::size_t n = 0; n < sources.size(); ++n) {
    const GeodesicSource& s = sources[n];
    const detail::Located at = detail::locate(g, charts, s, "geodesic distance");
    out.source_points.push_back(at.point);
    out.source_samples.push_back(at.sample);
    std::vector<std::size_t> beyond;
    for (std::size_t p : rings_around(g, copies, at.sample, options.exact_rings, beyond))
      march.seed(p, (g.positions.values[g.halo.owner_slot[p]] - at.point).norm(),
                 static_cast<std::uint32_t>(n));
    double radius = std::numeric_limits<double>::infinity();
    for (std::size_t p : beyond)
      radius = std::min(radius, (g.positions.values[g.halo.owner_slot[p]] - at.point).norm());
    out.exact_radius.push_back(radius);
  }
  march.run(options.max_distance);
  out.updates = march.updates();
  out.distance = march.take();
  out.field = ChartField<double>(g.layout, 0.0);
  for_each_core(*g.layout, [&](Index, std::int64_t, std::int64_t, std::size_t s) {
    out.field.values[s] = out.distance[g.halo.sample_of_slot[s]];
  });
  exchange(g.halo, out.field);
  for (double d : out.distance)
    if (d < kInf) {
      ++out.reached;
      out.max_value = std::max(out.max_value, d);
    }
  out.seconds = clock.seconds();
  return out;
}

std::vector<double> geodesic_at_vertices(const ChartGrids& g, const chart::ChartSet& charts,
                                         const GeodesicResult& result, std::size_t count) {
  std::vector<double> out = read_at_vertices(g, charts, result.field, count);
  for (std::size_t v = 0; v < count; ++v) {
    const Vector3d& x = charts.mesh.position(Vertex(static_cast<Index>(v)));
    for (std::size_t s = 0; s < result.source_points.size(); ++s) {
      const double straight = (x - result.source_points[s]).norm();
      if (straight < result.exact_radius[s]) out[v] = std::min(out[v], straight);
    }
  }
  return out;
}

}  // namespace rectatlas::pde
