#include <rectatlas/chart/borders.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace rectatlas::chart {
namespace {

class BorderWalker {
 public:
  BorderWalker(const Mesh& mesh, const cluster::Clustering& c) : mesh_(mesh), c_(c) {}

  //! A half-edge of a chart's face on the boundary of the chart's cut surface.
  bool is_border(Halfedge h) const {
    const Face f = mesh_.face(h);
    if (!f.is_valid()) return false;
    const Face g = mesh_.face(mesh_.opposite(h));
    return !g.is_valid() || c_.face_cluster[g.idx()] != c_.face_cluster[f.idx()] ||
           c_.edge_seam[mesh_.edge(h).idx()] != 0;
  }
  Index chart_of(Halfedge h) const { return c_.face_cluster[mesh_.face(h).idx()]; }
  //! The partner side: the opposite half-edge when it is a chart's border, else invalid.
  Halfedge partner(Halfedge h) const {
    const Halfedge o = mesh_.opposite(h);
    return mesh_.face(o).is_valid() ? o : Halfedge();
  }
  //! The next border half-edge counter-clockwise around h's chart, turning about to_vertex(h)
  //! through the chart's glued edges.
  Halfedge next_border(Halfedge h) const {
    Halfedge x = mesh_.next(h);
    for (std::size_t guard = 0; guard < mesh_.num_halfedges(); ++guard) {
      if (is_border(x)) return x;
      x = mesh_.next(mesh_.opposite(x));
    }
    throw MethodError(fmt::format("chart {}: its boundary does not close at vertex {}", chart_of(h),
                                  mesh_.to_vertex(h).idx()));
  }

 private:
  const Mesh& mesh_;
  const cluster::Clustering& c_;
};

}  // namespace

Borders find_borders(const Mesh& mesh, const cluster::Clustering& clustering) {
  const BorderWalker walk(mesh, clustering);
  const std::size_t charts = clustering.clusters.size();
  Borders out;
  out.loops.resize(charts);
  out.fixed.assign(mesh.num_vertices(), 0);

  // The loops as half-edges, one per chart (a disk has one boundary loop).
  std::vector<std::vector<Halfedge>> loops(charts);
  std::vector<char> seen(mesh.num_halfedges(), 0);
  for (Halfedge start : mesh.halfedges()) {
    if (seen[start.idx()] != 0 || !walk.is_border(start)) continue;
    const Index chart = walk.chart_of(start);
    if (!loops[chart].empty())
      throw MethodError(fmt::format("chart {} has more than one boundary loop", chart));
    Halfedge h = start;
    do {
      seen[h.idx()] = 1;
      loops[chart].push_back(h);
      h = walk.next_border(h);
    } while (h != start);
  }
  for (std::size_t k = 0; k < charts; ++k)
    if (loops[k].empty()) throw MethodError(fmt::format("chart {} has no boundary", k));

  // cut_after[h]: a segment ends at to_vertex(h). Two consecutive half-edges stay in one segment
  // only if their partners are consecutive too (the same neighbour, continuing) and the loop does
  // not turn back on itself (the tip of a slit cut by a seam).
  std::vector<char> cut_after(mesh.num_halfedges(), 0);
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Halfedge a = loop[i], b = loop[(i + 1) % loop.size()];
      const Halfedge pa = walk.partner(a), pb = walk.partner(b);
      bool same = pa.is_valid() == pb.is_valid() && b != mesh.opposite(a);
      if (same && pa.is_valid()) same = walk.next_border(pb) == pa;
      if (!same) cut_after[a.idx()] = 1;
    }
  // A loop that never changes neighbour (one chart alone on an open surface, or a chart whose
  // whole border is one other chart) is cut at its lowest vertex, and so is the partner side.
  for (const auto& loop : loops) {
    if (std::any_of(loop.begin(), loop.end(), [&](Halfedge h) { return cut_after[h.idx()] != 0; }))
      continue;
    std::size_t best = 0;
    for (std::size_t i = 1; i < loop.size(); ++i)
      if (mesh.to_vertex(loop[i]).idx() < mesh.to_vertex(loop[best]).idx()) best = i;
    cut_after[loop[best].idx()] = 1;
    const Halfedge next = loop[(best + 1) % loop.size()];
    if (const Halfedge p = walk.partner(next); p.is_valid()) cut_after[p.idx()] = 1;
  }

  // Runs between cuts become segment sides; a run whose partner run exists already reuses that
  // segment, reversed.
  std::unordered_map<Index, Index> segment_starting_at;  // first half-edge → segment
  for (std::size_t k = 0; k < charts; ++k) {
    const auto& loop = loops[k];
    std::size_t first = 0;
    while (cut_after[loop[first].idx()] == 0) ++first;
    first = (first + 1) % loop.size();
    std::vector<LoopStep> steps;
    std::vector<Halfedge> run;
    for (std::size_t n = 0; n < loop.size(); ++n) {
      const Halfedge h = loop[(first + n) % loop.size()];
      run.push_back(h);
      if (cut_after[h.idx()] == 0) continue;
      const Halfedge partner_start = walk.partner(run.back());
      const auto it = partner_start.is_valid() ? segment_starting_at.find(partner_start.idx())
                                               : segment_starting_at.end();
      if (it != segment_starting_at.end()) {
        steps.push_back({it->second, true});
      } else {
        Segment s;
        s.chart = static_cast<Index>(k);
        s.other_chart = partner_start.is_valid() ? walk.chart_of(partner_start) : kInvalidIndex;
        s.start = mesh.from_vertex(run.front());
        s.end = mesh.to_vertex(run.back());
        for (Halfedge x : run)
          s.length +=
              (mesh.position(mesh.to_vertex(x)) - mesh.position(mesh.from_vertex(x))).norm();
        s.halfedges = run;
        const auto id = static_cast<Index>(out.segments.size());
        segment_starting_at.emplace(run.front().idx(), id);
        out.segments.push_back(std::move(s));
        steps.push_back({id, false});
      }
      out.fixed[mesh.to_vertex(h).idx()] = 1;
      run.clear();
    }
    // ℓ starts at the step whose start vertex has the lowest index.
    const auto start_of = [&](const LoopStep& st) {
      const Segment& s = out.segments[st.segment];
      return (st.reversed ? s.end : s.start).idx();
    };
    const auto lowest = std::min_element(
        steps.begin(), steps.end(),
        [&](const LoopStep& a, const LoopStep& b) { return start_of(a) < start_of(b); });
    std::rotate(steps.begin(), lowest, steps.end());
    out.loops[k] = std::move(steps);
  }
  return out;
}

namespace {

void check_gamma(double gamma) {
  if (!(gamma > 0.0) || !std::isfinite(gamma))
    throw UsageError(fmt::format("texels per unit must be positive and finite, not {}", gamma));
}

// Gives every segment `texels(s)` rounded to the nearest even integer, at least 2 (§5.2: even
// lengths make every perimeter even). A chart bounded by one segment (an island inside another
// chart, a hemisphere) would get a perimeter of 2, too short for a 1 × 1 rectangle, and force γ
// up for the whole atlas: such a segment gets 4 texels instead.
template <class Texels>
void round_texel_lengths(Borders& borders, Texels texels) {
  for (Segment& s : borders.segments)
    s.texels = std::max<std::int64_t>(2, 2 * std::llround(texels(s) / 2.0));
  for (const auto& loop : borders.loops)
    if (loop.size() == 1) {
      Segment& s = borders.segments[loop.front().segment];
      s.texels = std::max<std::int64_t>(s.texels, 4);
    }
}

}  // namespace

void assign_texel_lengths(Borders& borders, double gamma) {
  check_gamma(gamma);
  round_texel_lengths(borders, [gamma](const Segment& s) { return s.length * gamma; });
}

void assign_balanced_texel_lengths(Borders& borders, double gamma,
                                   const std::vector<double>& target_perimeter, double max_factor,
                                   std::vector<double>* start,
                                   const std::vector<std::uint8_t>* settled) {
  check_gamma(gamma);
  const std::size_t charts = borders.loops.size();
  if (target_perimeter.size() != charts || !(max_factor >= 1.0))
    throw UsageError("assign_balanced_texel_lengths: one target per chart and max_factor >= 1");
  if ((start && !start->empty() && start->size() != charts) ||
      (settled && !settled->empty() && settled->size() != charts))
    throw UsageError("assign_balanced_texel_lengths: one starting factor and mark per chart");
  std::vector<double> factor(charts, 1.0), perimeter(charts);
  if (start && !start->empty()) factor = *start;
  const auto fixed = [&](std::size_t k) { return settled && !settled->empty() && (*settled)[k]; };
  // Fixed point: each chart scales its factor by target / current perimeter; a segment takes the
  // geometric mean of its two charts' factors, so both sides still agree on its length.
  const auto texels = [&](const Segment& s) {
    const double a = factor[s.chart];
    const double b = s.other_chart == kInvalidIndex ? a : factor[s.other_chart];
    return gamma * s.length * std::sqrt(a * b);
  };
  for (int it = 0; it < 8; ++it) {
    std::fill(perimeter.begin(), perimeter.end(), 0.0);
    for (std::size_t k = 0; k < charts; ++k)
      for (const LoopStep& st : borders.loops[k])
        perimeter[k] += texels(borders.segments[st.segment]);
    for (std::size_t k = 0; k < charts; ++k)
      if (!fixed(k) && perimeter[k] > 0.0 && target_perimeter[k] > 0.0)
        factor[k] = std::clamp(factor[k] * target_perimeter[k] / perimeter[k], 1.0 / max_factor,
                               max_factor);
  }
  round_texel_lengths(borders, texels);
  if (start) *start = std::move(factor);
}

std::vector<std::int64_t> loop_perimeters(const Borders& borders) {
  std::vector<std::int64_t> out;
  out.reserve(borders.loops.size());
  for (const auto& loop : borders.loops) {
    std::int64_t p = 0;
    for (const LoopStep& st : loop) p += borders.segments[st.segment].texels;
    out.push_back(p);
  }
  return out;
}

std::string check_borders(const Mesh& mesh, const cluster::Clustering& clustering,
                          const Borders& borders) {
  const BorderWalker walk(mesh, clustering);
  std::vector<int> uses(mesh.num_halfedges(), 0);
  for (std::size_t k = 0; k < borders.loops.size(); ++k) {
    const auto& loop = borders.loops[k];
    if (loop.empty()) return fmt::format("chart {} has an empty loop", k);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const LoopStep& st = loop[i];
      const Segment& s = borders.segments[st.segment];
      const LoopStep& nx = loop[(i + 1) % loop.size()];
      const Segment& n = borders.segments[nx.segment];
      const Vertex end = st.reversed ? s.start : s.end;
      const Vertex next_start = nx.reversed ? n.end : n.start;
      if (end != next_start)
        return fmt::format("chart {}: step {} ends at vertex {} but the next starts at {}", k, i,
                           end.idx(), next_start.idx());
      if (borders.fixed[end.idx()] == 0)
        return fmt::format("chart {}: segments meet at vertex {}, which is not fixed", k,
                           end.idx());
      const Index side_chart = st.reversed ? s.other_chart : s.chart;
      if (side_chart != k)
        return fmt::format("chart {}: step {} walks segment {} of chart {}", k, i, st.segment,
                           side_chart);
      for (std::size_t j = 0; j < s.halfedges.size(); ++j) {
        const Halfedge h =
            st.reversed ? mesh.opposite(s.halfedges[s.halfedges.size() - 1 - j]) : s.halfedges[j];
        if (!walk.is_border(h) || walk.chart_of(h) != k)
          return fmt::format("chart {}: segment {} holds half-edge {}, not on its border", k,
                             st.segment, h.idx());
        ++uses[h.idx()];
      }
    }
  }
  for (Halfedge h : mesh.halfedges())
    if (walk.is_border(h) && uses[h.idx()] != 1)
      return fmt::format("border half-edge {} of chart {} is in {} segment sides (expected 1)",
                         h.idx(), walk.chart_of(h), uses[h.idx()]);
  for (std::size_t i = 0; i < borders.segments.size(); ++i) {
    const Segment& s = borders.segments[i];
    if (s.halfedges.empty()) return fmt::format("segment {} is empty", i);
    if (s.other_chart == kInvalidIndex) {
      for (Halfedge h : s.halfedges)
        if (walk.partner(h).is_valid())
          return fmt::format(
              "segment {} claims the mesh boundary but half-edge {} has a face "
              "across",
              i, h.idx());
    }
  }
  return {};
}

}  // namespace rectatlas::chart
