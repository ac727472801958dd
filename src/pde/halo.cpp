// The halo plan: each halo slot's source found by following side runs from chart to chart
// (include/rectatlas/pde/halo.h has the rules).

#include <rectatlas/mesh/error.h>
#include <rectatlas/pde/halo.h>

#include <fmt/format.h>

#include <algorithm>

#include "pde/lattice.h"

namespace rectatlas::pde {

namespace {

constexpr Turn kIdentity{1, 0, 0, 1};

Turn times(const Turn& a, const Turn& b) {
  return {static_cast<std::int8_t>(a[0] * b[0] + a[1] * b[2]),
          static_cast<std::int8_t>(a[0] * b[1] + a[1] * b[3]),
          static_cast<std::int8_t>(a[2] * b[0] + a[3] * b[2]),
          static_cast<std::int8_t>(a[2] * b[1] + a[3] * b[3])};
}

Turn quarter_turns(int q) {
  switch (q & 3) {
    case 1:
      return {0, -1, 1, 0};
    case 2:
      return {-1, 0, 0, -1};
    case 3:
      return {0, 1, -1, 0};
    default:
      return kIdentity;
  }
}

struct Source {
  std::size_t local = 0;
  Turn turn = kIdentity;  //!< texel-frame vectors of the halo's chart → the source's chart
};

// The turns are rotations and reflections: the inverse is the transpose.
Turn transposed(const Turn& m) { return {m[0], m[2], m[1], m[3]}; }

// Sources of one halo texel; none and not `beyond` when every route ran out of hops. `beyond`:
// a route ended on the mesh boundary under Dirichlet.
struct Found {
  std::vector<Source> sources;
  bool beyond = false;
};

class Resolver {
 public:
  Resolver(const TexelTopology& t, Boundary b) : t_(t), boundary_(b) {}

  Found resolve(Index k, const Texel& g, const Turn& m, int hops) const {
    const chart::ChartRectangle& r = t_.rectangles[k];
    const std::int64_t w = r.width, h = r.height;
    if (g[0] >= 0 && g[1] >= 0 && g[0] <= w && g[1] <= h)
      return {{{t_.local(k, g[0], g[1]), m}}, false};
    if (hops >= kMaxHops) return {{}, false};
    const bool out_x = g[0] < 0 || g[0] > w, out_y = g[1] < 0 || g[1] > h;
    const int side_y = g[1] < 0 ? 0 : 2, side_x = g[0] > w ? 1 : 3;
    if (out_x != out_y) {
      const int side = out_y ? side_y : side_x;
      return across(k, g, m, hops, side, out_y ? g[0] : g[1]);
    }
    // Beyond a corner: across either side there.
    Found a = across(k, g, m, hops, side_y, g[0] < 0 ? 0 : w);
    Found b = across(k, g, m, hops, side_x, g[1] < 0 ? 0 : h);
    if (a.sources.empty() && b.sources.empty()) return {{}, a.beyond || b.beyond};
    if (a.sources.empty()) return b;
    if (b.sources.empty()) return a;
    if (same(a, b)) return a;
    Found mean = a;
    for (const Source& s : b.sources)
      if (std::none_of(mean.sources.begin(), mean.sources.end(), [&](const Source& o) {
            return t_.sample_of_local[o.local] == t_.sample_of_local[s.local];
          }))
        mean.sources.push_back(s);
    return mean;
  }

 private:
  static constexpr int kMaxHops = 12;

  bool same(const Found& a, const Found& b) const {
    if (a.sources.size() != b.sources.size()) return false;
    for (std::size_t n = 0; n < a.sources.size(); ++n)
      if (t_.sample_of_local[a.sources[n].local] != t_.sample_of_local[b.sources[n].local])
        return false;
    return true;
  }

  // Across `side` of chart k at position `along` of its axis (a run end: the first run there).
  Found across(Index k, const Texel& g, const Turn& m, int hops, int side,
               std::int64_t along) const {
    const chart::ChartRectangle& r = t_.rectangles[k];
    for (const SideRun& sr : t_.runs[k]) {
      const chart::BorderRun& run = sr.run;
      if (side_index(run.side) != side || along < run.begin || along > run.begin + run.texels)
        continue;
      if (run.neighbour == kInvalidIndex) {
        if (boundary_ == Boundary::kDirichlet) return {{}, true};
        return resolve(k, mirror(g, side, r), times(mirror_turn(side), m), hops + 1);
      }
      return resolve(run.neighbour, sr.to_neighbour.apply(g),
                     times(quarter_turns(sr.to_neighbour.turns), m), hops + 1);
    }
    return {{}, false};
  }

  static Texel mirror(const Texel& g, int side, const chart::ChartRectangle& r) {
    switch (side) {
      case 0:
        return {g[0], -g[1]};
      case 1:
        return {2 * r.width - g[0], g[1]};
      case 2:
        return {g[0], 2 * r.height - g[1]};
      default:
        return {-g[0], g[1]};
    }
  }
  static Turn mirror_turn(int side) {
    return side % 2 == 0 ? Turn{1, 0, 0, -1} : Turn{-1, 0, 0, 1};
  }

  const TexelTopology& t_;
  Boundary boundary_;
};

}  // namespace

HaloPlan halo_plan(const TexelTopology& t, const std::shared_ptr<const GridLayout>& layout,
                   const HaloOptions& options) {
  if (layout->num_charts() != t.num_charts())
    throw UsageError("halo plan: the layout is not of this topology's charts");
  HaloPlan p;
  p.layout = layout;
  p.options = options;
  const GridLayout& l = *layout;
  const auto slot_of_local = [&](std::size_t local) {
    const auto [k, at] = t.chart_texel(local);
    return l.index(k, at[0], at[1]);
  };
  p.sample_of_slot.assign(l.size(), kNoSample);
  p.owner_slot.resize(t.num_samples());
  for (std::size_t id = 0; id < t.num_samples(); ++id)
    p.owner_slot[id] = slot_of_local(t.owner[id]);
  const Resolver resolver(t, options.boundary);
  const int r = l.halo;
  for (Index k = 0; k < t.num_charts(); ++k) {
    const std::int64_t w = l.width[k], h = l.height[k];
    for (std::int64_t j = -r; j <= h + r; ++j)
      for (std::int64_t i = -r; i <= w + r; ++i) {
        const std::size_t dst = l.index(k, i, j);
        if (l.in_core(k, i, j)) {
          const std::size_t local = t.local(k, i, j);
          const std::size_t id = t.sample_of_local[local];
          p.sample_of_slot[dst] = id;
          if (t.owner[id] != local) {
            p.sync_dst.push_back(dst);
            p.sync_src.push_back(p.owner_slot[id]);
          }
          continue;
        }
        Found f = resolver.resolve(k, {i, j}, kIdentity, 0);
        if (f.sources.empty() && f.beyond) {
          p.fixed_dst.push_back(dst);
          continue;
        }
        if (f.sources.empty()) {
          ++p.unresolved;
          const std::int64_t ci = std::clamp<std::int64_t>(i, 0, w),
                             cj = std::clamp<std::int64_t>(j, 0, h);
          f.sources.push_back({t.local(k, ci, cj), kIdentity});
        }
        if (f.sources.size() == 1) {
          p.copy_dst.push_back(dst);
          p.copy_src.push_back(slot_of_local(f.sources[0].local));
          p.copy_turn.push_back(transposed(f.sources[0].turn));
        } else {
          if (p.mean_first.empty()) p.mean_first.push_back(0);
          p.mean_dst.push_back(dst);
          for (const Source& s : f.sources) {
            p.mean_src.push_back(slot_of_local(s.local));
            p.mean_turn.push_back(transposed(s.turn));
          }
          p.mean_first.push_back(p.mean_src.size());
        }
      }
  }
  if (p.mean_first.empty()) p.mean_first.push_back(0);
  return p;
}

}  // namespace rectatlas::pde
