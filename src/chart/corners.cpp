#include <rectatlas/chart/corners.h>
#include <rectatlas/chart/embed.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "chart/clustering_editor.h"
#include "chart/loop_fit.h"
#include "chart/loop_walk.h"

namespace rectatlas::chart {
namespace {

// What a corner costs the corner search when no loop vertex within a texel can take it, in units
// of the relative similarity residual (loop_fit.h): enough to break near-ties, no more.
constexpr double kInsertionCost = 1e-3;

using detail::edge_length;
using detail::Position;
using detail::positions;
using detail::walk;

Vertex step_start(const Borders& b, const LoopStep& st) {
  const Segment& s = b.segments[st.segment];
  return st.reversed ? s.end : s.start;
}

// Splits the segment of step `i` of chart k's loop after `j` of its walked half-edges
// (0 < j < count), giving the walked first part `first_texels`; patches every loop using it.
void split_step(const Mesh& mesh, Borders& b, Index k, std::size_t i, std::size_t j,
                std::int64_t first_texels) {
  const LoopStep st = b.loops[k][i];
  const Index id = st.segment;
  Segment tail;
  {
    Segment& s = b.segments[id];
    const std::size_t n = s.halfedges.size();
    const std::size_t q = st.reversed ? n - j : j;  // split index in stored order
    tail.chart = s.chart;
    tail.other_chart = s.other_chart;
    tail.halfedges.assign(s.halfedges.begin() + static_cast<std::ptrdiff_t>(q), s.halfedges.end());
    s.halfedges.resize(q);
    const std::int64_t stored_first = st.reversed ? s.texels - first_texels : first_texels;
    tail.texels = s.texels - stored_first;
    s.texels = stored_first;
    tail.start = mesh.from_vertex(tail.halfedges.front());
    tail.end = s.end;
    s.end = tail.start;
    s.length = 0.0;
    for (Halfedge h : s.halfedges) s.length += edge_length(mesh, h);
    for (Halfedge h : tail.halfedges) tail.length += edge_length(mesh, h);
    b.fixed[tail.start.idx()] = 1;
  }
  const auto tail_id = static_cast<Index>(b.segments.size());
  const Index charts[2] = {tail.chart, tail.other_chart};
  b.segments.push_back(std::move(tail));
  for (int side = 0; side < 2; ++side) {
    const Index c = charts[side];
    if (c == kInvalidIndex || (side == 1 && c == charts[0])) continue;
    auto& loop = b.loops[c];
    for (std::size_t x = 0; x < loop.size(); ++x) {
      if (loop[x].segment != id) continue;
      const bool rev = loop[x].reversed;
      // Walked forwards the old segment comes first; walked backwards the new tail does.
      const LoopStep first = rev ? LoopStep{tail_id, true} : LoopStep{id, false};
      const LoopStep second = rev ? LoopStep{id, true} : LoopStep{tail_id, false};
      loop[x] = first;
      loop.insert(loop.begin() + static_cast<std::ptrdiff_t>(x) + 1, second);
      ++x;
    }
  }
}

std::int64_t perimeter(const Borders& b, Index k) {
  std::int64_t p = 0;
  for (const LoopStep& st : b.loops[k]) p += b.segments[st.segment].texels;
  return p;
}

Eigen::Vector2d uv_at(const Mesh& mesh, const detail::ClusteringEditor& editor, Halfedge out) {
  const Face f = mesh.face(out);
  return editor.corner_uv(f, mesh.corner_index(f, mesh.from_vertex(out)));
}

// Splits the border edge of walked half-edge `hw` at fraction t (0 < t < 1) along it through the
// editor (a corner's UV is interpolated along the edge, new faces keep their chart), and puts the
// new half-edge into its segment, `segment` (the one whose step walks hw).
// Returns the new vertex. The surface is unchanged: the vertex lies on the edge.
Vertex insert_on_border(Mesh& mesh, detail::ClusteringEditor& editor, Borders& b, Index segment,
                        Halfedge hw, double t) {
  const Edge e = mesh.edge(hw);
  const Halfedge h0 = mesh.halfedge(e, 0), h1 = mesh.opposite(h0);
  // After the split h0 runs a → m, then the tail m → b; h1 runs m → a, after b → m.
  const auto [m, h2] = editor.split_edge(e, hw == h0 ? t : 1.0 - t);
  const Halfedge h3 = mesh.opposite(h2);
  b.fixed.resize(mesh.num_vertices(), 0);
  // The segment gains the new half-edge next to the old one.
  std::vector<Halfedge>& hs = b.segments[segment].halfedges;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    if (hs[i] == h0) {
      hs.insert(hs.begin() + static_cast<std::ptrdiff_t>(i) + 1, h2);
      return m;
    }
    if (hs[i] == h1) {
      hs.insert(hs.begin() + static_cast<std::ptrdiff_t>(i), h3);
      return m;
    }
  }
  throw MethodError(
      fmt::format("place_corners: border edge {} is not in segment {}", e.idx(), segment));
}

// The corner search of CornerOptions over one chart's loop `pos` (perimeter p texels), from
// §5.2's placement: a placement is a loop position for the lower-left corner and a width.
class CornerSearch {
 public:
  using Placeable = std::function<bool(std::int64_t)>;
  CornerSearch(const std::vector<Position>& pos, std::vector<Eigen::Vector2d> phase1,
               std::int64_t p, Placeable placeable, Placeable on_vertex, std::size_t lower_left,
               std::int64_t width)
      : pos_(pos),
        phase1_(std::move(phase1)),
        placed_(pos.size()),
        weight_(pos.size()),
        p_(p),
        placeable_(std::move(placeable)),
        on_vertex_(std::move(on_vertex)),
        lower_left_(lower_left),
        width_(width) {
    // Each loop vertex weighs half the texels of its two loop edges.
    const auto perimeter = static_cast<double>(p);
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const double next = i + 1 < pos.size() ? pos[i + 1].offset : perimeter;
      const double prev = i > 0 ? pos[i - 1].offset : pos.back().offset - perimeter;
      weight_[i] = 0.5 * (next - prev);
    }
    best_ = score(pos_[lower_left_].offset, width_);
  }

  // The seeds (loop position, §5.2's width from there) with widths within
  // options.width_search; then the loop vertices nearest where the best placement's similarity
  // puts the rectangle's corners on the flattening, each as the lower-left corner with widths
  // within options.refine_width of the side leaving it, while that finds a better placement.
  void run(const std::vector<std::pair<std::size_t, std::int64_t>>& seeds,
           const CornerOptions& options) {
    for (const auto& [index, w0] : seeds) try_widths(index, w0, options.width_search);
    for (int round = 0; round < options.refine_rounds; ++round) {
      // The loop vertices nearest the best placement's corners, before trying any of them.
      score(pos_[lower_left_].offset, width_);  // `placed_` of the best placement
      const std::int64_t w = width_, h = p_ / 2 - width_;
      const auto right = static_cast<double>(w), top = static_cast<double>(h);
      const Eigen::Vector2d corner[4] = {{0.0, 0.0}, {right, 0.0}, {right, top}, {0.0, top}};
      std::size_t nearest[4] = {0, 0, 0, 0};
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d target =
            detail::similarity_preimage(phase1_, placed_, weight_, corner[c]);
        for (std::size_t i = 1; i < pos_.size(); ++i)
          if ((phase1_[i] - target).squaredNorm() < (phase1_[nearest[c]] - target).squaredNorm())
            nearest[c] = i;
      }
      bool improved = false;
      for (int c = 0; c < 4; ++c)
        improved = try_widths(nearest[c], c % 2 == 0 ? w : h, options.refine_width) || improved;
      if (!improved) break;
    }
  }
  std::size_t lower_left() const { return lower_left_; }
  std::int64_t width() const { return width_; }

 private:
  double residual(double lower_left, std::int64_t width) {
    for (std::size_t i = 0; i < pos_.size(); ++i) {
      double t = pos_[i].offset - lower_left;
      if (t < 0.0) t += static_cast<double>(p_);
      placed_[i] = rectangle_point(t, width, p_ / 2 - width);
    }
    return detail::similarity_residual(phase1_, placed_, weight_);
  }

  // The residual, plus kInsertionCost for each of the three other corners that no loop vertex
  // within a texel can take. On a coarse mesh such a corner splits a large triangle: a placement
  // one texel off an exact one (a 106 × 546 strip of a 64-sided cylinder placed as 105 × 547)
  // won on the residual by rounding while inserting two vertices. On the shared meshes the cost
  // leaves SE as it was and inserts fewer corners (dragon 471 → 318, bunny 110 → 63).
  double score(double lower_left, std::int64_t width) {
    const double r = residual(lower_left, width);
    const auto wrap = [this](std::int64_t t) { return ((t % p_) + p_) % p_; };
    const std::int64_t base = std::llround(lower_left);
    int inserted = 0;
    for (std::int64_t t : {base + width, base + p_ / 2, base + p_ / 2 + width})
      inserted += on_vertex_(wrap(t)) ? 0 : 1;
    return r + kInsertionCost * inserted;
  }

  // Widths within `window` of w0 with the lower-left corner at loop position `index`; true when
  // one became the best.
  bool try_widths(std::size_t index, std::int64_t w0, std::int64_t window) {
    const double offset = pos_[index].offset;
    // Only a lower-left corner at a whole texel: one inside a segment moves when it is placed.
    if (static_cast<double>(std::llround(offset)) != offset) return false;
    const auto wrap = [this](std::int64_t t) { return ((t % p_) + p_) % p_; };
    const std::int64_t base = wrap(std::llround(offset));
    if (!placeable_(wrap(base + p_ / 2))) return false;
    bool improved = false;
    for (std::int64_t w = w0 - window; w <= w0 + window; ++w) {
      if (w < 1 || p_ / 2 - w < 1 || !placeable_(wrap(base + w)) ||
          !placeable_(wrap(base + p_ / 2 + w)))
        continue;
      // §5.2's own choice stays unless another is better by more than rounding.
      const double r = score(offset, w);
      if (r < best_ - 1e-9) {
        best_ = r;
        lower_left_ = index;
        width_ = w;
        improved = true;
      }
    }
    return improved;
  }

  const std::vector<Position>& pos_;
  std::vector<Eigen::Vector2d> phase1_, placed_;
  std::vector<double> weight_;
  std::int64_t p_;
  Placeable placeable_;
  Placeable on_vertex_;
  std::size_t lower_left_;
  std::int64_t width_;
  double best_ = 0.0;
};

// One chart's loop positions (loop_walk.h) as targets of its corners, in texel offsets from the
// loop's start along its perimeter p.
class LoopTargets {
 public:
  LoopTargets(const std::vector<Position>& pos, std::int64_t p) : pos_(pos), p_(p) {
    // Offsets grow along the loop, so the step holding a target is found by bisection among the
    // step starts instead of a scan of the loop for each of up to 32 × 14 targets.
    for (std::size_t i = 0; i < pos.size(); ++i)
      if (pos[i].j == 0) starts_.push_back(i);
  }

  std::int64_t wrap(std::int64_t t) const { return ((t % p_) + p_) % p_; }
  //! The loop position of the start of the step that holds texel offset `target`.
  std::size_t step_holding(std::int64_t target) const {
    const auto after =
        std::upper_bound(starts_.begin(), starts_.end(), static_cast<double>(target) + 1e-9,
                         [&](double t, std::size_t i) { return t < pos_[i].offset; });
    return after == starts_.begin() ? std::size_t{0} : *(after - 1);
  }
  //! A corner target is placeable at a step start, or inside a segment that has a vertex.
  bool placeable(std::int64_t target) const {
    const std::size_t step_pos = step_holding(target);
    return std::llround(pos_[step_pos].offset) == target ||
           (step_pos + 1 < pos_.size() && pos_[step_pos + 1].j != 0);
  }
  //! Whether a corner at `target` lands on a loop vertex: the start of its step, or one inside
  //! the step within a texel of it (the placement moves that one there).
  bool on_vertex(std::int64_t target) const {
    const double t = static_cast<double>(target);
    const std::size_t step_pos = step_holding(target);
    if (std::llround(pos_[step_pos].offset) == target) return true;
    auto i = std::lower_bound(pos_.begin() + static_cast<std::ptrdiff_t>(step_pos) + 1, pos_.end(),
                              t - 1.0, [](const Position& q, double x) { return q.offset < x; });
    for (; i != pos_.end() && i->j != 0 && i->offset <= t + 1.0; ++i)
      if (i->step == pos_[step_pos].step) return true;
    return false;
  }

 private:
  const std::vector<Position>& pos_;
  std::int64_t p_;
  std::vector<std::size_t> starts_;
};

// A loop vertex as the lower-left corner: its distance to the nearest corner of the Phase I
// box, and which corner that is (0 lower-left, then counter-clockwise).
struct Candidate {
  double distance;
  std::size_t index;
  int corner;
};

// The bounding box of chart k's Phase I flattening, in its frame. The face list predates
// place_corners()' insertions, whose faces lie inside the faces they split.
std::array<Eigen::Vector2d, 2> phase1_box(const cluster::Clustering& clustering,
                                          const detail::ClusteringEditor& editor, Index k) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (Face f : clustering.clusters[k].faces)
    for (int j = 0; j < 3; ++j) {
      lo = lo.cwiseMin(editor.corner_uv(f, j));
      hi = hi.cwiseMax(editor.corner_uv(f, j));
    }
  return {lo, hi};
}

// Lower-left candidates: boundary vertices by distance to the nearest corner of the box. The
// side leaving a corner counter-clockwise is the box's bottom from its lower-left, its right
// side from the lower-right, and so on, which sets the aspect α of w = ⌊p / (2 + 2α)⌋.
std::vector<Candidate> lower_left_candidates(const std::vector<Eigen::Vector2d>& phase1,
                                             const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const Eigen::Vector2d box[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < phase1.size(); ++i) {
    Candidate c{std::numeric_limits<double>::infinity(), i, 0};
    for (int b = 0; b < 4; ++b) {
      const double d = (phase1[i] - box[b]).squaredNorm();
      if (d < c.distance) c = {d, i, b};
    }
    candidates.push_back(c);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
  return candidates;
}

// w = ⌊p / (2 + 2α)⌋ with α the aspect of the box (its size) seen from box corner `corner`.
std::int64_t formula_width(const Eigen::Vector2d& size, std::int64_t p, int corner) {
  const double side = corner % 2 == 0 ? size.x() : size.y();
  const double other = corner % 2 == 0 ? size.y() : size.x();
  const double aspect = side > 0.0 ? other / side : 1.0;
  return static_cast<std::int64_t>(
      std::floor(static_cast<double>(p) / (2.0 + 2.0 * aspect) + 1e-9));
}

struct Placement {
  std::size_t lower_left = kInvalidIndex;  //!< loop position of the lower-left corner
  std::int64_t width = 0;
};

// The upper-right corner sits at p/2 past the lower-left, the lower-right at w and the
// upper-left at p/2 + w: the nearest candidates first, and w within three texels of the
// formula, until all three land where a vertex can take them.
Placement first_placement(const std::vector<Candidate>& candidates, const LoopTargets& loop,
                          const std::vector<Position>& pos, std::int64_t p,
                          const Eigen::Vector2d& size) {
  for (std::size_t n = 0; n < std::min<std::size_t>(candidates.size(), 32); ++n) {
    const Candidate& c = candidates[n];
    const std::int64_t w0 = formula_width(size, p, c.corner);
    const std::int64_t base = loop.wrap(std::llround(pos[c.index].offset));
    if (!loop.placeable(loop.wrap(base + p / 2))) continue;
    for (std::int64_t d = 0; d <= 3; ++d)
      for (std::int64_t cand : {w0 - d, w0 + d}) {
        if (cand < 1 || p / 2 - cand < 1) continue;
        if (loop.placeable(loop.wrap(base + cand)) &&
            loop.placeable(loop.wrap(base + p / 2 + cand)))
          return {c.index, cand};
      }
  }
  return {};
}

// Where chart k's lower-left corner goes, by §5.2 and the corner search of CornerOptions; its
// lower_left is invalid when no placement lands every corner where a vertex can take it.
Placement choose_placement(const std::vector<Position>& pos, std::int64_t p,
                           const std::vector<Candidate>& candidates,
                           std::vector<Eigen::Vector2d> phase1, const Eigen::Vector2d& size,
                           const CornerOptions& options) {
  const LoopTargets loop(pos, p);
  Placement at = first_placement(candidates, loop, pos, p, size);
  if (at.lower_left == kInvalidIndex || options.lower_left_candidates == 0 || p / 2 < 2) return at;
  std::vector<std::pair<std::size_t, std::int64_t>> seeds;
  for (std::size_t n = 0; n < std::min(candidates.size(), options.lower_left_candidates); ++n)
    seeds.emplace_back(candidates[n].index, formula_width(size, p, candidates[n].corner));
  CornerSearch search(
      pos, std::move(phase1), p, [&loop](std::int64_t t) { return loop.placeable(t); },
      [&loop](std::int64_t t) { return loop.on_vertex(t); }, at.lower_left, at.width);
  search.run(seeds, options);
  return {search.lower_left(), search.width()};
}
// Moves a lower-left corner inside a segment to a vertex: splits the segment there at the
// nearest whole texel, strictly inside it. Returns the lower-left's loop position in the new
// positions of chart k's loop, `pos`: the nearest step start (also when the split rounded to an
// end of the segment).
std::size_t split_at_lower_left(Mesh& mesh, Borders& borders, Index k, std::vector<Position>& pos,
                                std::size_t ll) {
  const Position at = pos[ll];
  double seg_start = 0.0;
  for (std::size_t i = 0; i < at.step; ++i)
    seg_start += static_cast<double>(borders.segments[borders.loops[k][i].segment].texels);
  const std::int64_t texels = borders.segments[borders.loops[k][at.step].segment].texels;
  const std::int64_t first = std::llround(at.offset - seg_start);
  if (first >= 1 && first <= texels - 1) split_step(mesh, borders, k, at.step, at.j, first);
  pos = positions(mesh, borders, k);
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (pos[i].j == 0 && std::abs(pos[i].offset - at.offset) < gap) {
      gap = std::abs(pos[i].offset - at.offset);
      ll = i;
    }
  return ll;
}

// No vertex within a texel of the target (§5.2's rare case): inserts one on the border edge
// that holds the target, at its arc-length fraction, into the step that starts at loop
// position step_pos (texel offset `start`). Returns its loop position in the new `pos`;
// kInvalidIndex when it is not found there.
std::size_t insert_corner(Mesh& mesh, detail::ClusteringEditor& editor, Borders& borders, Index k,
                          std::vector<Position>& pos, std::size_t step_pos, std::int64_t start,
                          std::int64_t target) {
  const auto& loop = borders.loops[k];
  std::size_t edge_pos = step_pos;
  for (std::size_t i = step_pos + 1; i < pos.size() && pos[i].j != 0; ++i)
    if (pos[i].offset <= static_cast<double>(target)) edge_pos = i;
  const double a = pos[edge_pos].offset;
  const double z =
      edge_pos + 1 < pos.size() && pos[edge_pos + 1].j != 0
          ? pos[edge_pos + 1].offset
          : static_cast<double>(start + borders.segments[loop[pos[step_pos].step].segment].texels);
  const double t = std::clamp((static_cast<double>(target) - a) / (z - a), 0.05, 0.95);
  const std::size_t target_step = pos[step_pos].step;
  const Vertex m = insert_on_border(mesh, editor, borders, loop[pos[edge_pos].step].segment,
                                    pos[edge_pos].out, t);
  pos = positions(mesh, borders, k);
  // On a seam the chart walks the split edge twice; the corner is the copy in this step.
  std::size_t pick = kInvalidIndex;
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (pos[i].vertex == m && pos[i].step == target_step && pos[i].j != 0) pick = i;
  return pick;
}

// Puts a corner at texel offset `target` of chart k's loop (which starts at its lower-left):
// the step holding it is split at the vertex nearest it, or at one inserted there. False when
// an inserted vertex is not found where it was inserted.
bool place_corner(Mesh& mesh, detail::ClusteringEditor& editor, Borders& borders, Index k,
                  std::int64_t target) {
  std::vector<Position> pos = positions(mesh, borders, k);
  // The step containing the target: the last step start at or before it.
  std::size_t step_pos = 0;
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (pos[i].j == 0 && pos[i].offset <= static_cast<double>(target) + 1e-9) step_pos = i;
  const std::int64_t start = std::llround(pos[step_pos].offset);
  if (start == target) return true;  // a fixed vertex is there already
  std::size_t pick = kInvalidIndex;
  double err = std::numeric_limits<double>::infinity();
  for (std::size_t i = step_pos + 1; i < pos.size() && pos[i].j != 0; ++i) {
    const double e = std::abs(pos[i].offset - static_cast<double>(target));
    if (e < err) {
      err = e;
      pick = i;
    }
  }
  if (pick == kInvalidIndex || err > 1.0) {
    pick = insert_corner(mesh, editor, borders, k, pos, step_pos, start, target);
    if (pick == kInvalidIndex) return false;
  }
  split_step(mesh, borders, k, pos[pick].step, pos[pick].j, target - start);
  return true;
}

// Chart k's rectangle w × h and its corners on its loop (§5.2), which then starts at the
// lower-left corner; empty, or why it failed.
std::string place_chart(Mesh& mesh, const cluster::Clustering& clustering, Borders& borders,
                        Index k, const CornerOptions& options, detail::ClusteringEditor& editor,
                        ChartRectangle& rectangle) {
  const std::int64_t p = perimeter(borders, k);
  const auto [lo, hi] = phase1_box(clustering, editor, k);
  std::vector<Position> pos = positions(mesh, borders, k);
  // The loop's vertices in the Phase I flattening, for the candidates and the search.
  std::vector<Eigen::Vector2d> phase1(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) phase1[i] = uv_at(mesh, editor, pos[i].out);
  const std::vector<Candidate> candidates = lower_left_candidates(phase1, lo, hi);
  const Eigen::Vector2d size = hi - lo;
  Placement at = choose_placement(pos, p, candidates, std::move(phase1), size, options);
  if (p / 2 < 2) return fmt::format("a side would get no texel (perimeter {})", p);
  if (at.lower_left == kInvalidIndex) {
    // Nowhere without inserting a vertex: take the nearest candidate and insert (below).
    const Candidate& c = candidates.front();
    at.lower_left = c.index;
    at.width = std::clamp<std::int64_t>(formula_width(size, p, c.corner), 1, p / 2 - 1);
  }
  if (pos[at.lower_left].j > 0)
    at.lower_left = split_at_lower_left(mesh, borders, k, pos, at.lower_left);
  // From here on ℓ starts at the lower-left corner; later splits only insert steps after it.
  auto& loop = borders.loops[k];
  std::rotate(loop.begin(), loop.begin() + static_cast<std::ptrdiff_t>(pos[at.lower_left].step),
              loop.end());
  const std::int64_t w = at.width, h = p / 2 - w;
  for (std::int64_t target : {w, w + h, 2 * w + h})
    if (!place_corner(mesh, editor, borders, k, target))
      return "an inserted corner vertex is not on the border it was inserted on";
  rectangle.width = w;
  rectangle.height = h;
  return {};
}

// The steps where chart k's corners start, at offsets 0, w, w + h and 2w + h; false when one
// is not at a step start. Found only after every chart is placed: a later chart's split can
// insert steps into the loop of a chart placed before it (never ahead of its lower-left step,
// and never moving an offset).
bool find_corner_steps(const Borders& borders, Index k, ChartRectangle& r) {
  const auto& loop = borders.loops[k];
  const std::int64_t want[4] = {0, r.width, r.width + r.height, 2 * r.width + r.height};
  std::int64_t offset = 0;
  int found = 0;
  for (std::size_t i = 0; i < loop.size() && found < 4; ++i) {
    if (offset == want[found]) {
      r.corner_step[found] = i;
      r.corners[found] = step_start(borders, loop[i]);
      ++found;
    }
    offset += borders.segments[loop[i].segment].texels;
  }
  return found == 4;
}

}  // namespace

CornerResult place_corners(Mesh& mesh, cluster::Clustering& clustering, Borders& borders,
                           const CornerOptions& options) {
  if (options.width_search < 0 || options.refine_rounds < 0 || options.refine_width < 0)
    throw UsageError("place_corners: width_search, refine_rounds and refine_width must be >= 0");
  CornerResult result;
  const std::size_t charts = borders.loops.size();
  result.charts.resize(charts);
  // One editor for every insertion: building and committing it costs O(#faces).
  detail::ClusteringEditor editor(mesh, clustering);
  const auto fail = [&](Index k, std::string why) {
    editor.commit();
    result.ok = false;
    result.failed_chart = k;
    result.reason = std::move(why);
    return result;
  };
  for (Index k = 0; k < charts; ++k) {
    std::string why = place_chart(mesh, clustering, borders, k, options, editor, result.charts[k]);
    if (!why.empty()) return fail(k, std::move(why));
  }
  editor.commit();
  for (Index k = 0; k < charts; ++k)
    if (!find_corner_steps(borders, k, result.charts[k]))
      return fail(k, "the corners could not be placed at whole texels");
  result.ok = true;
  return result;
}

std::vector<std::int64_t> step_offsets(const Borders& borders, Index chart,
                                       const ChartRectangle& rectangle) {
  const auto& loop = borders.loops[chart];
  std::vector<std::int64_t> out(loop.size(), 0);
  std::int64_t offset = 0;
  for (std::size_t m = 0; m < loop.size(); ++m) {
    const std::size_t i = (rectangle.corner_step[0] + m) % loop.size();
    out[i] = offset;
    offset += borders.segments[loop[i].segment].texels;
  }
  return out;
}

std::string check_corners(const Borders& borders, const CornerResult& corners) {
  if (!corners.ok) return "corners were not placed: " + corners.reason;
  for (Index k = 0; k < corners.charts.size(); ++k) {
    const ChartRectangle& r = corners.charts[k];
    if (r.width < 1 || r.height < 1) return fmt::format("chart {} has an empty side", k);
    const std::vector<std::int64_t> off = step_offsets(borders, k, r);
    const std::int64_t want[4] = {0, r.width, r.width + r.height, 2 * r.width + r.height};
    for (int c = 0; c < 4; ++c) {
      if (off[r.corner_step[c]] != want[c])
        return fmt::format("chart {}: corner {} sits at offset {}, not {}", k, c,
                           off[r.corner_step[c]], want[c]);
      if (borders.fixed[r.corners[c].idx()] == 0)
        return fmt::format("chart {}: corner vertex {} is not fixed", k, r.corners[c].idx());
      if (step_start(borders, borders.loops[k][r.corner_step[c]]) != r.corners[c])
        return fmt::format("chart {}: corner {} is not where its step starts", k, c);
    }
    std::int64_t p = 0;
    for (const LoopStep& st : borders.loops[k]) p += borders.segments[st.segment].texels;
    if (p != 2 * (r.width + r.height))
      return fmt::format("chart {}: perimeter {} is not 2(w + h) = {}", k, p,
                         2 * (r.width + r.height));
  }
  return {};
}

}  // namespace rectatlas::chart
