// The texel topology: surface sample ids by joining the texels every run pairs, frame changes
// from each run's two ends, and corner stars by walking around each corner from chart to chart.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/union_find.h>
#include <rectatlas/pde/topology.h>

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "pde/lattice.h"

namespace rectatlas::pde {

Texel FrameChange::apply(const Texel& p) const {
  const Texel r = rotate(p, turns);
  return {r[0] + offset[0], r[1] + offset[1]};
}

FrameChange FrameChange::inverse() const {
  const int back = (4 - turns) % 4;
  const Texel o = rotate(offset, back);
  return {back, {-o[0], -o[1]}};
}

FrameChange FrameChange::after(const FrameChange& first) const {
  const Texel o = rotate(first.offset, turns);
  return {(turns + first.turns) % 4, {o[0] + offset[0], o[1] + offset[1]}};
}

std::pair<Index, Texel> TexelTopology::chart_texel(std::size_t l) const {
  const auto it = std::upper_bound(first_local.begin(), first_local.end(), l);
  const auto k = static_cast<Index>(it - first_local.begin() - 1);
  const std::size_t row = static_cast<std::size_t>(rectangles[k].width + 1);
  const std::size_t at = l - first_local[k];
  return {k, {static_cast<std::int64_t>(at % row), static_cast<std::int64_t>(at / row)}};
}

namespace {

// The inward normal of each side, bottom, right, top, left.
constexpr std::array<Texel, 4> kInward{{{0, 1}, {-1, 0}, {0, -1}, {1, 0}}};

FrameChange run_frame_change(const chart::BorderRun& r, const chart::ChartRectangle& own,
                             const chart::ChartRectangle& other, Index k) {
  const Texel p0 = chart::side_sample(r.side, r.begin, own);
  const Texel p1 = chart::side_sample(r.side, r.begin + r.texels, own);
  const std::int64_t n0 = r.reversed ? r.neighbour_begin + r.texels : r.neighbour_begin;
  const std::int64_t n1 = r.reversed ? r.neighbour_begin : r.neighbour_begin + r.texels;
  const Texel q0 = chart::side_sample(r.neighbour_side, n0, other);
  const Texel q1 = chart::side_sample(r.neighbour_side, n1, other);
  const Texel d{(p1[0] - p0[0]) / r.texels, (p1[1] - p0[1]) / r.texels};
  const Texel e{(q1[0] - q0[0]) / r.texels, (q1[1] - q0[1]) / r.texels};
  int turns = 0;
  while (turns < 4 && rotate(d, turns) != e) ++turns;
  const Texel in = rotate(kInward[side_index(r.side)], turns);
  const Texel out = kInward[side_index(r.neighbour_side)];
  if (turns == 4 || in[0] != -out[0] || in[1] != -out[1])
    throw MethodError(fmt::format(
        "texel topology: chart {}'s {} run at {} meets chart {} with a reflection (a chart of "
        "negative orientation)",
        k, chart::side_name(r.side), r.begin, r.neighbour));
  const Texel rp = rotate(p0, turns);
  return {turns, {q0[0] - rp[0], q0[1] - rp[1]}};
}

void check_table(std::span<const chart::ChartRectangle> rects, const chart::BorderTable& table) {
  if (table.size() != rects.size())
    throw UsageError(
        fmt::format("texel topology: {} border lists for {} charts", table.size(), rects.size()));
  for (std::size_t k = 0; k < rects.size(); ++k) {
    if (rects[k].width < 1 || rects[k].height < 1)
      throw UsageError(fmt::format("texel topology: chart {} is {}x{} texels", k, rects[k].width,
                                   rects[k].height));
    for (const chart::BorderRun& r : table[k]) {
      const std::int64_t len = side_length(r.side, rects[k]);
      if (r.texels < 1 || r.begin < 0 || r.begin + r.texels > len)
        throw UsageError(
            fmt::format("texel topology: chart {}'s {} run {}+{} leaves its side of {}", k,
                        chart::side_name(r.side), r.begin, r.texels, len));
      if (r.neighbour == kInvalidIndex) continue;
      if (r.neighbour >= rects.size())
        throw UsageError(fmt::format("texel topology: chart {} borders chart {}, of {} charts", k,
                                     r.neighbour, rects.size()));
      const std::int64_t other = side_length(r.neighbour_side, rects[r.neighbour]);
      if (r.neighbour_begin < 0 || r.neighbour_begin + r.texels > other)
        throw UsageError(fmt::format(
            "texel topology: chart {}'s {} run at {} reaches past chart {}'s {} side", k,
            chart::side_name(r.side), r.begin, r.neighbour, chart::side_name(r.neighbour_side)));
    }
  }
}

// fn(k, run, s, a) for every texel s = 0 … texels of every run of chart k with a neighbour, a
// the texel in chart k's frame, until fn returns false.
template <class Fn>
void for_each_seam_texel(const TexelTopology& t, Fn&& fn) {
  for (std::size_t c = 0; c < t.num_charts(); ++c) {
    const auto k = static_cast<Index>(c);
    for (const SideRun& sr : t.runs[k]) {
      const chart::BorderRun& r = sr.run;
      if (r.neighbour == kInvalidIndex) continue;
      for (std::int64_t s = 0; s <= r.texels; ++s)
        if (!fn(k, sr, s, chart::side_sample(r.side, r.begin + s, t.rectangles[k]))) return;
    }
  }
}

void join_samples(TexelTopology& t) {
  detail::UnionFind sets(t.num_local());
  for_each_seam_texel(t, [&](Index k, const SideRun& sr, std::int64_t, const Texel& a) {
    const Texel b = sr.to_neighbour.apply(a);
    sets.unite(static_cast<Index>(t.local(k, a[0], a[1])),
               static_cast<Index>(t.local(sr.run.neighbour, b[0], b[1])));
    return true;
  });
  // Roots are the smallest local number of each set (UnionFind keeps the smaller root): ids
  // follow the owners' order.
  t.sample_of_local.assign(t.num_local(), 0);
  std::vector<std::size_t> id_of_root(t.num_local(), SIZE_MAX);
  for (std::size_t l = 0; l < t.num_local(); ++l) {
    const std::size_t root = sets.find(static_cast<Index>(l));
    if (id_of_root[root] == SIZE_MAX) {
      id_of_root[root] = t.owner.size();
      t.owner.push_back(root);
      t.copies.push_back(0);
    }
    const std::size_t id = id_of_root[root];
    t.sample_of_local[l] = id;
    if (t.copies[id] < 255) ++t.copies[id];
  }
  t.on_boundary.assign(t.owner.size(), 0);
  for (std::size_t k = 0; k < t.num_charts(); ++k)
    for (const SideRun& sr : t.runs[k]) {
      if (sr.run.neighbour != kInvalidIndex) continue;
      for (std::int64_t s = 0; s <= sr.run.texels; ++s) {
        const Texel a = chart::side_sample(sr.run.side, sr.run.begin + s, t.rectangles[k]);
        t.on_boundary[t.sample_of_local[t.local(static_cast<Index>(k), a[0], a[1])]] = 1;
      }
    }
}

// Around the point at loop position p of chart k, leaving along `forward` (towards p + 1) or
// the other way: the run that holds that step, and where it goes.
struct Crossing {
  bool ok = false;  //!< false on the mesh boundary
  Index chart = kInvalidIndex;
  std::int64_t at = 0;        //!< the point's loop position in that chart
  bool came_forward = false;  //!< we arrive along that chart's step towards at + 1
};

Crossing cross(const TexelTopology& t, Index k, std::int64_t p, bool forward) {
  const chart::ChartRectangle& r = t.rectangles[k];
  const std::int64_t perimeter = 2 * (r.width + r.height);
  const std::int64_t q = forward ? (p + 1) % perimeter : (p + perimeter - 1) % perimeter;
  const std::int64_t step = forward ? p : q;  // the step runs from `step` to step + 1
  const auto [side, lo] = loop_step(step, r);
  for (const SideRun& sr : t.runs[k]) {
    const chart::BorderRun& run = sr.run;
    if (side_index(run.side) != side || lo < run.begin || lo + 1 > run.begin + run.texels) continue;
    if (run.neighbour == kInvalidIndex) return {};
    const chart::ChartRectangle& o = t.rectangles[run.neighbour];
    const std::int64_t at = loop_position(sr.to_neighbour.apply(loop_point(p, r)), o);
    const std::int64_t other = loop_position(sr.to_neighbour.apply(loop_point(q, r)), o);
    const std::int64_t po = 2 * (o.width + o.height);
    return {true, run.neighbour, at, other == (at + 1) % po};
  }
  return {};
}

int quadrants(std::int64_t p, const chart::ChartRectangle& r) { return is_corner(p, r) ? 1 : 2; }

CornerStar walk_star(const TexelTopology& t, Index k, std::int64_t p) {
  CornerStar star;
  const chart::ChartRectangle& r0 = t.rectangles[k];
  star.sample = t.sample_of_local[t.local(k, loop_point(p, r0)[0], loop_point(p, r0)[1])];
  const auto entry = [&](Index c, std::int64_t at) {
    const chart::ChartRectangle& r = t.rectangles[c];
    return StarEntry{c, loop_point(at, r), quadrants(at, r)};
  };
  star.charts.push_back(entry(k, p));
  // Counter-clockwise around the point is backwards along each chart's (counter-clockwise)
  // loop: leave chart k along its step into p, arrive in the next chart along its step out.
  Index c = k;
  std::int64_t at = p;
  bool forward = false;
  const std::size_t limit = 4 * static_cast<std::size_t>(t.copies[star.sample]) + 8;
  bool closed = false;
  for (std::size_t n = 0; n < limit; ++n) {
    const Crossing x = cross(t, c, at, forward);
    if (!x.ok) break;
    if (x.chart == k && x.at == p) {
      closed = true;
      break;
    }
    star.charts.push_back(entry(x.chart, x.at));
    c = x.chart;
    at = x.at;
    forward = !x.came_forward;
  }
  if (!closed) {
    star.boundary = true;
    // Open star: gather the charts the other way round too, and put them in front.
    std::vector<StarEntry> before;
    c = k;
    at = p;
    forward = true;
    for (std::size_t n = 0; n < limit; ++n) {
      const Crossing x = cross(t, c, at, forward);
      if (!x.ok || (x.chart == k && x.at == p)) break;
      before.push_back(entry(x.chart, x.at));
      c = x.chart;
      at = x.at;
      forward = !x.came_forward;
    }
    star.charts.insert(star.charts.begin(), before.rbegin(), before.rend());
  }
  for (const StarEntry& e : star.charts) star.valence += e.quadrants;
  star.boundary = star.boundary || t.on_boundary[star.sample] != 0;
  star.extraordinary = star.boundary || star.valence != 4;
  return star;
}

void find_stars(TexelTopology& t) {
  // Quadrants of every sample over its copies: 1 at a rectangle corner, 2 on a side, 4 inside.
  std::vector<int> quadrant_sum(t.num_samples(), 0);
  for (std::size_t k = 0; k < t.num_charts(); ++k) {
    const chart::ChartRectangle& r = t.rectangles[k];
    for (std::int64_t p = 0; p < 2 * (r.width + r.height); ++p) {
      const Texel at = loop_point(p, r);
      quadrant_sum[t.sample_of_local[t.local(static_cast<Index>(k), at[0], at[1])]] +=
          quadrants(p, r);
    }
  }
  std::vector<char> done(t.num_samples(), 0);
  for (std::size_t k = 0; k < t.num_charts(); ++k) {
    const chart::ChartRectangle& r = t.rectangles[k];
    for (std::int64_t p = 0; p < 2 * (r.width + r.height); ++p) {
      const Texel at = loop_point(p, r);
      const std::size_t id = t.sample_of_local[t.local(static_cast<Index>(k), at[0], at[1])];
      if (done[id] || (!is_corner(p, r) && quadrant_sum[id] == 4)) continue;
      done[id] = 1;
      t.stars.push_back(walk_star(t, static_cast<Index>(k), p));
    }
  }
  std::sort(t.stars.begin(), t.stars.end(),
            [](const CornerStar& a, const CornerStar& b) { return a.sample < b.sample; });
  for (const CornerStar& s : t.stars) {
    t.extraordinary += s.extraordinary ? 1 : 0;
    t.boundary_extraordinary += s.extraordinary && s.boundary ? 1 : 0;
  }
}

}  // namespace

TexelTopology texel_topology(std::span<const chart::ChartRectangle> rectangles,
                             const chart::BorderTable& table) {
  check_table(rectangles, table);
  TexelTopology t;
  t.rectangles.assign(rectangles.begin(), rectangles.end());
  t.first_local.push_back(0);
  for (const chart::ChartRectangle& r : rectangles)
    t.first_local.push_back(t.first_local.back() + static_cast<std::size_t>(r.width + 1) *
                                                       static_cast<std::size_t>(r.height + 1));
  t.runs.resize(rectangles.size());
  for (std::size_t k = 0; k < rectangles.size(); ++k)
    for (const chart::BorderRun& r : table[k])
      t.runs[k].push_back({r, r.neighbour == kInvalidIndex
                                  ? FrameChange{}
                                  : run_frame_change(r, rectangles[k], rectangles[r.neighbour],
                                                     static_cast<Index>(k))});
  join_samples(t);
  find_stars(t);
  return t;
}

std::string check_topology(const TexelTopology& t) {
  std::string problem;
  for_each_seam_texel(t, [&](Index k, const SideRun& sr, std::int64_t s, const Texel& a) {
    const chart::BorderRun& r = sr.run;
    const std::int64_t along =
        r.reversed ? r.neighbour_begin + r.texels - s : r.neighbour_begin + s;
    const Texel b = chart::side_sample(r.neighbour_side, along, t.rectangles[r.neighbour]);
    if (sr.to_neighbour.apply(a) != b)
      problem = fmt::format("chart {}'s {} run at {}: texel {} does not map onto {}", k,
                            chart::side_name(r.side), r.begin, s, along);
    else if (t.sample_of_local[t.local(k, a[0], a[1])] !=
             t.sample_of_local[t.local(r.neighbour, b[0], b[1])])
      problem = fmt::format("chart {}'s {} run at {}: texel {} has two ids", k,
                            chart::side_name(r.side), r.begin, s);
    return problem.empty();
  });
  if (!problem.empty()) return problem;
  for (std::size_t id = 0; id < t.num_samples(); ++id)
    if (t.sample_of_local[t.owner[id]] != id)
      return fmt::format("sample {}: its owner is not one of its copies", id);
  return {};
}

}  // namespace rectatlas::pde
