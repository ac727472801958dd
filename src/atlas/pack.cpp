// atlas::pack: the size search around the skyline strips of skyline.h and the MaxRects bins of
// maxrects.h, the one texture per chart mode, and what reads an Atlas (check_atlas, atlas_uv,
// metrics). Charts come in similar sizes (Phase II sizes them by area), which fixed-order
// packers handle badly: MaxRects alone reaches PE 0.87-0.95 on the shared meshes, Burke et
// al.'s best-fit skyline, which picks the block by the gap, 0.91-0.96 over enough strip widths
// (BENCHMARKS.md). So the search is mostly strips: many widths, each with one of five skyline
// variants, every layout made into a texture size (squared, rounded, padded to the aspect
// bound) and the smallest kept; then, for squares and powers of two, the smaller sizes are
// tried as bins, with strips and MaxRects.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/stopwatch.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>

#include "atlas/maxrects.h"
#include "atlas/skyline.h"

namespace rectatlas::atlas {
namespace {

using detail::BlockSize;
using detail::Box;
using detail::FitRule;

// Sides and gutters up to 2^24, and blocks adding up to at most 2^56 pixels (checked), keep
// every area and every bin size inside 64 bits.
constexpr std::int64_t kMaxSide = std::int64_t{1} << 24;

std::int64_t ceil_power_of_two(std::int64_t n) {
  std::int64_t p = 1;
  while (p < n) p *= 2;
  return p;
}

// A texture's size as PackOptions::square and power_of_two ask.
std::pair<std::int64_t, std::int64_t> square_and_round(std::int64_t w, std::int64_t h,
                                                       const PackOptions& o) {
  if (o.square) w = h = std::max(w, h);
  if (o.power_of_two) return {ceil_power_of_two(w), ceil_power_of_two(h)};
  return {w, h};
}

void validate(const std::vector<chart::ChartRectangle>& rectangles, const PackOptions& o) {
  if (o.gutter < 0 || o.gutter > kMaxSide)
    throw UsageError(
        fmt::format("pack: the gutter must be in 0 .. {}, not {}", kMaxSide, o.gutter));
  if (!(o.max_aspect >= 1.0) || !std::isfinite(o.max_aspect))
    throw UsageError(
        fmt::format("pack: max_aspect must be a finite number >= 1, not {}", o.max_aspect));
  for (std::size_t k = 0; k < rectangles.size(); ++k) {
    const chart::ChartRectangle& r = rectangles[k];
    if (r.width < 1 || r.height < 1 || r.width > kMaxSide || r.height > kMaxSide)
      throw UsageError(fmt::format("pack: chart {} is {}x{} texels; sides must be in 1 .. {}", k,
                                   r.width, r.height, kMaxSide));
  }
  double area = 0.0;
  for (const chart::ChartRectangle& r : rectangles)
    area += static_cast<double>(r.width + 1 + 2 * std::int64_t{o.gutter}) *
            static_cast<double>(r.height + 1 + 2 * std::int64_t{o.gutter});
  if (area > std::ldexp(1.0, 56))
    throw UsageError(fmt::format("pack: the blocks add up to {:.3g} pixels, more than 2^56", area));
}

// The MaxRects tries in a bin, (block order, rule), in order.
constexpr std::pair<int, FitRule> kTries[] = {
    {0, FitRule::kBottomLeft}, {0, FitRule::kBestShortSide}, {1, FitRule::kBestShortSide},
    {0, FitRule::kBestArea},   {2, FitRule::kBestShortSide}, {1, FitRule::kBestLongSide}};

// The skyline variants, by how far a flatter skyline may win over the best fit (each wins on
// some of the shared meshes; which side of the gap, or which of equal widths first, made no
// difference there), and the block placements all strips together may take: what bounds the
// time, more strips for fewer charts.
constexpr double kSlacks[] = {0.0, 0.02, 0.05, 0.1, 0.2};
constexpr double kStripPlacements = 60000.0;
constexpr int kMinStrips = 60, kMaxStrips = 1200;
// The fill the widest strips are sized for: a strip this full is max_aspect times wider than
// tall.
constexpr double kFill = 0.85;

// Layouts of the blocks in strips (skyline.h) and bins (maxrects.h), in inner sizes: the
// texture less the gutter along its left and bottom edges.
class Layouts {
 public:
  Layouts(const std::vector<BlockSize>& blocks, bool rotate) : blocks_(blocks), rotate_(rotate) {
    for (const double slack : kSlacks) {
      detail::SkylineOptions o;
      o.rotate = rotate;
      o.level_slack = slack;
      strips_.emplace_back(blocks, o);
    }
    const auto sorted = [&](auto key) {
      std::vector<std::size_t> order(blocks.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return key(blocks[a]) > key(blocks[b]);
      });
      return order;
    };
    orders_[0] = sorted([](const BlockSize& b) { return b.w * b.h; });
    orders_[1] = sorted([](const BlockSize& b) { return std::max(b.w, b.h); });
    orders_[2] = sorted([](const BlockSize& b) { return b.w + b.h; });
  }

  std::size_t strip_variants() const { return strips_.size(); }

  // Strip variant v, w wide: the height used (boxes() hold the layout), or -1.
  std::int64_t strip(std::size_t v, std::int64_t w) { return strips_[v].pack(w, boxes_); }

  // True when a strip variant or a MaxRects try fills a w × h bin; boxes() then hold it.
  bool fits(std::int64_t w, std::int64_t h) {
    for (detail::SkylinePacker& s : strips_) {
      const std::int64_t used = s.pack(w, boxes_);
      if (used >= 0 && used <= h) return true;
    }
    for (const auto& [order, rule] : kTries)
      if (fill(orders_[static_cast<std::size_t>(order)], rule, w, h)) return true;
    return false;
  }

  const std::vector<Box>& boxes() const { return boxes_; }

 private:
  bool fill(const std::vector<std::size_t>& order, FitRule rule, std::int64_t w, std::int64_t h) {
    detail::MaxRectsBin bin(w, h);
    scratch_.resize(blocks_.size());
    for (std::size_t k : order) {
      const std::optional<Box> box = bin.insert(blocks_[k].w, blocks_[k].h, rotate_, rule);
      if (!box) return false;
      scratch_[k] = *box;
    }
    boxes_.swap(scratch_);
    return true;
  }

  const std::vector<BlockSize>& blocks_;
  bool rotate_;
  std::vector<detail::SkylinePacker> strips_;
  std::array<std::vector<std::size_t>, 3> orders_;
  std::vector<Box> boxes_, scratch_;
};

// The single-atlas search over texture sizes; the best layout so far is kept.
class Search {
 public:
  Search(const std::vector<BlockSize>& blocks, const PackOptions& o)
      : o_(o), blocks_(blocks), layouts_(blocks, o.allow_rotation) {
    for (const BlockSize& b : blocks) {
      area_ += static_cast<double>(b.w) * static_cast<double>(b.h);
      // The narrowest strip that takes every block.
      narrowest_ = std::max(narrowest_, o.allow_rotation ? std::min(b.w, b.h) : b.w);
    }
  }

  Atlas run() {
    if (!blocks_.empty()) {
      // Strips of many widths first; their best bounds the search of smaller squares or
      // power-of-two sizes.
      const double side = std::sqrt(area_);
      if (o_.square)
        strips(0.95 * side, 1.02 * side / std::sqrt(kFill));
      else
        strips(side / std::sqrt(o_.max_aspect), side * std::sqrt(o_.max_aspect / kFill));
      if (o_.power_of_two)
        powers_of_two();
      else if (o_.square)
        squares();
    }
    Atlas a;
    if (best_.empty()) best_size_ = atlas_size(o_.gutter, o_.gutter);
    a.width = best_size_[0];
    a.height = best_size_[1];
    a.textures = {{a.width, a.height}};
    for (std::size_t k = 0; k < best_.size(); ++k)
      a.charts.push_back(
          {best_[k].x + o_.gutter, best_[k].y + o_.gutter, best_[k].w != blocks_[k].w, 0});
    return a;
  }

 private:
  // Keeps the layouts' current boxes if they give a smaller atlas than the best so far, or one
  // as small with fewer charts turned (turning only where it helps).
  void keep() {
    std::int64_t w = 0, h = 0;
    std::size_t turned = 0;
    const std::vector<Box>& boxes = layouts_.boxes();
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      w = std::max(w, boxes[k].x + boxes[k].w);
      h = std::max(h, boxes[k].y + boxes[k].h);
      turned += boxes[k].w != blocks_[k].w ? 1 : 0;
    }
    const std::array<std::int64_t, 2> size = atlas_size(w + o_.gutter, h + o_.gutter);
    const std::int64_t area = size[0] * size[1], best = best_size_[0] * best_size_[1];
    if (best_.empty() || area < best || (area == best && turned < best_turned_)) {
      best_size_ = size;
      best_turned_ = turned;
      best_ = boxes;
    }
  }

  // Whether a texture of w × h takes the blocks (kept if so).
  bool attempt(std::int64_t w, std::int64_t h) {
    if (w - o_.gutter < 1 || h - o_.gutter < 1 || !layouts_.fits(w - o_.gutter, h - o_.gutter))
      return false;
    keep();
    return true;
  }

  // The texture around a bounding box, as square, powers of two and the aspect bound ask.
  std::array<std::int64_t, 2> atlas_size(std::int64_t w, std::int64_t h) const {
    w = std::max<std::int64_t>(w, 1);
    h = std::max<std::int64_t>(h, 1);
    std::tie(w, h) = square_and_round(w, h, o_);
    const auto round = [&](std::int64_t n) { return o_.power_of_two ? ceil_power_of_two(n) : n; };
    const auto least = [&](std::int64_t longer) {
      return round(
          static_cast<std::int64_t>(std::ceil(static_cast<double>(longer) / o_.max_aspect)));
    };
    w = std::max(w, least(h));
    h = std::max(h, least(w));
    return {w, h};
  }

  // Skyline strips of evenly spread inner widths from lo to hi, the variants taking turns.
  void strips(double lo, double hi) {
    const double n = static_cast<double>(blocks_.size());
    const int count = std::clamp(static_cast<int>(kStripPlacements / n), kMinStrips, kMaxStrips);
    for (int i = 0; i < count; ++i) {
      const auto w = std::max(
          narrowest_, static_cast<std::int64_t>(std::ceil(lo + (hi - lo) * (i + 0.5) / count)));
      if (layouts_.strip(static_cast<std::size_t>(i) % layouts_.strip_variants(), w) >= 0) keep();
    }
  }

  // Bisection on the side of square textures, between the side of the blocks' area and the
  // best so far.
  void squares() {
    std::int64_t lo = static_cast<std::int64_t>(std::sqrt(area_)) + o_.gutter - 1;
    std::int64_t hi = best_size_[0];
    while (hi - lo > 1) {
      const std::int64_t mid = lo + (hi - lo) / 2;
      if (attempt(mid, mid))
        hi = mid;
      else
        lo = mid;
    }
  }

  // Power-of-two textures smaller than the best so far, in order of area (2^a × 2^b within the
  // aspect bound, the squarer and then the wider first at equal area); the first that takes
  // the blocks is the smallest.
  void powers_of_two() {
    const int spread =
        o_.square ? 0 : static_cast<int>(std::floor(std::log2(o_.max_aspect) + 1e-9));
    const std::int64_t best = best_size_[0] * best_size_[1];
    for (int sum = 0; (std::int64_t{1} << sum) < best; ++sum)
      for (int d = sum % 2; d <= std::min(spread, sum); d += 2) {
        const int a = (sum + d) / 2, b = (sum - d) / 2;
        const std::int64_t big = std::int64_t{1} << a, small = std::int64_t{1} << b;
        if (static_cast<double>(big - o_.gutter) * static_cast<double>(small - o_.gutter) < area_)
          continue;
        if (attempt(big, small) || (d > 0 && attempt(small, big))) return;
      }
  }

  const PackOptions& o_;
  const std::vector<BlockSize>& blocks_;
  Layouts layouts_;
  double area_ = 0.0;
  std::int64_t narrowest_ = 1;
  std::array<std::int64_t, 2> best_size_{0, 0};
  std::size_t best_turned_ = 0;
  std::vector<Box> best_;
};

Atlas pack_per_chart(const std::vector<chart::ChartRectangle>& rectangles, const PackOptions& o) {
  Atlas a;
  for (std::size_t k = 0; k < rectangles.size(); ++k) {
    std::int64_t w = rectangles[k].width + 1 + 2 * std::int64_t{o.gutter},
                 h = rectangles[k].height + 1 + 2 * std::int64_t{o.gutter};
    std::tie(w, h) = square_and_round(w, h, o);
    a.charts.push_back({o.gutter, o.gutter, false, k});
    a.textures.push_back({w, h});
    a.width = std::max(a.width, w);
    a.height = std::max(a.height, h);
  }
  return a;
}

}  // namespace

TextureSize texture_size(const Atlas& atlas, const Placement& placement) {
  if (atlas.textures.empty()) return {atlas.width, atlas.height};
  return atlas.textures.at(placement.texture);
}

Atlas pack(const std::vector<chart::ChartRectangle>& rectangles, const PackOptions& options) {
  const mesh::Stopwatch start;
  validate(rectangles, options);
  Atlas atlas;
  if (options.per_chart) {
    atlas = pack_per_chart(rectangles, options);
  } else {
    std::vector<BlockSize> blocks;  // with the gutter on their right and top
    blocks.reserve(rectangles.size());
    for (const chart::ChartRectangle& r : rectangles)
      blocks.push_back({r.width + 1 + options.gutter, r.height + 1 + options.gutter});
    atlas = Search(blocks, options).run();
  }
  atlas.seconds = start.seconds();
  return atlas;
}

Atlas side_by_side(const Atlas& atlas) {
  if (atlas.textures.size() <= 1) return atlas;
  std::vector<chart::ChartRectangle> pages;
  for (const TextureSize& t : atlas.textures) {
    chart::ChartRectangle r;
    r.width = std::max<std::int64_t>(t.width - 1, 1);
    r.height = std::max<std::int64_t>(t.height - 1, 1);
    pages.push_back(r);
  }
  PackOptions o;
  o.gutter = 1;
  o.allow_rotation = false;
  const Atlas layout = pack(pages, o);
  Atlas out = atlas;
  out.width = layout.width;
  out.height = layout.height;
  out.textures = {{layout.width, layout.height}};
  for (Placement& p : out.charts) {
    const Placement& page = layout.charts.at(p.texture);
    p = {page.x + p.x, page.y + p.y, p.rotated, 0};
  }
  return out;
}

std::string check_atlas(const std::vector<chart::ChartRectangle>& rectangles, const Atlas& atlas) {
  if (atlas.charts.size() != rectangles.size()) return "the atlas does not place every chart";
  std::int64_t widest = atlas.textures.empty() ? atlas.width : 0;
  std::int64_t tallest = atlas.textures.empty() ? atlas.height : 0;
  for (std::size_t t = 0; t < atlas.textures.size(); ++t) {
    const TextureSize& s = atlas.textures[t];
    if (s.width < 1 || s.height < 1)
      return fmt::format("texture {} is {}x{} pixels", t, s.width, s.height);
    widest = std::max(widest, s.width);
    tallest = std::max(tallest, s.height);
  }
  if (widest != atlas.width || tallest != atlas.height)
    return fmt::format("the atlas says {}x{} but its largest texture sides are {}x{}", atlas.width,
                       atlas.height, widest, tallest);
  struct Box {
    std::size_t texture;
    std::int64_t x0, y0, x1, y1;
    std::size_t id;
  };
  std::vector<Box> boxes;
  for (std::size_t k = 0; k < rectangles.size(); ++k) {
    const Placement& p = atlas.charts[k];
    const std::size_t textures = std::max<std::size_t>(atlas.textures.size(), 1);
    if (p.texture >= textures)
      return fmt::format("chart {} is on texture {} of {}", k, p.texture, textures);
    const TextureSize t = texture_size(atlas, p);
    const auto size = block_size(p, rectangles[k]);
    const Box b{p.texture, p.x, p.y, p.x + size[0], p.y + size[1], k};
    if (b.x0 < 0 || b.y0 < 0 || b.x1 > t.width || b.y1 > t.height)
      return fmt::format("chart {}'s block leaves its {}x{} texture", k, t.width, t.height);
    boxes.push_back(b);
  }
  // Sweep along x per texture: only boxes whose x ranges overlap are compared.
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) {
    return a.texture != b.texture ? a.texture < b.texture : a.x0 < b.x0;
  });
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1;
         j < boxes.size() && boxes[j].texture == boxes[i].texture && boxes[j].x0 < boxes[i].x1; ++j)
      if (boxes[j].y0 < boxes[i].y1 && boxes[i].y0 < boxes[j].y1)
        return fmt::format("the blocks of charts {} and {} overlap", boxes[i].id, boxes[j].id);
  return {};
}

std::vector<std::array<Eigen::Vector2d, 3>> atlas_uv(const chart::ChartSet& charts,
                                                     const Atlas& atlas) {
  std::vector<std::array<Eigen::Vector2d, 3>> out(charts.corner_uv.size());
  for (std::size_t f = 0; f < out.size(); ++f) {
    const Index k = charts.clustering.face_cluster[f];
    const TextureSize t = texture_size(atlas, atlas.charts[k]);
    const double width = static_cast<double>(t.width), height = static_cast<double>(t.height);
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2d q =
          atlas_position(atlas.charts[k], charts.rectangles[k], charts.corner_uv[f][c]);
      out[f][c] = {(q.x() + 0.5) / width, (q.y() + 0.5) / height};
    }
  }
  return out;
}

Metrics metrics(const chart::ChartSet& charts, const Atlas& atlas) {
  Metrics m;
  const param::StretchSummary s = chart::chart_stretch(charts);
  m.stretch_efficiency = s.efficiency;
  m.l2_stretch = s.l2;
  m.max_stretch = s.max_linf;
  double used = 0.0;
  for (const chart::ChartRectangle& r : charts.rectangles)
    used += static_cast<double>(r.width) * static_cast<double>(r.height);
  double total = atlas.textures.empty()
                     ? static_cast<double>(atlas.width) * static_cast<double>(atlas.height)
                     : 0.0;
  for (const TextureSize& t : atlas.textures)
    total += static_cast<double>(t.width) * static_cast<double>(t.height);
  m.packing_efficiency = total > 0.0 ? used / total : 0.0;
  m.texture_efficiency = m.stretch_efficiency * m.packing_efficiency;
  return m;
}

}  // namespace rectatlas::atlas
