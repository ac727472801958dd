#include <rectatlas/atlas.h>
#include <rectatlas/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace rectatlas::atlas {
namespace {

struct Block {
  std::int64_t w, h;  // with the gutter on the right and top
};

// Shelves of at most `width` pixels; returns the height used and fills `at`.
std::int64_t shelve(const std::vector<Block>& blocks, const std::vector<std::size_t>& order,
                    std::int64_t width, std::int64_t gutter, std::vector<Placement>& at,
                    std::int64_t& used_width) {
  std::int64_t x = gutter, y = gutter, shelf = 0;
  used_width = 0;
  for (std::size_t i : order) {
    const Block& b = blocks[i];
    if (x > gutter && x + b.w > width) {
      x = gutter;
      y += shelf;
      shelf = 0;
    }
    at[i] = {x, y};
    x += b.w;
    shelf = std::max(shelf, b.h);
    used_width = std::max(used_width, x);
  }
  return y + shelf;
}

}  // namespace

Atlas pack(const std::vector<chart::ChartRectangle>& rectangles, const PackOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.gutter < 0) throw UsageError("pack: the gutter must be >= 0");
  const std::int64_t g = options.gutter;
  std::vector<Block> blocks;
  double area = 0.0;
  std::int64_t widest = 1;
  for (std::size_t k = 0; k < rectangles.size(); ++k) {
    const chart::ChartRectangle& r = rectangles[k];
    if (r.width < 1 || r.height < 1)
      throw UsageError(fmt::format("pack: chart {} is {}x{} texels", k, r.width, r.height));
    blocks.push_back({r.width + 1 + g, r.height + 1 + g});
    area += static_cast<double>(blocks.back().w) * static_cast<double>(blocks.back().h);
    widest = std::max(widest, blocks.back().w + g);
  }
  std::vector<std::size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return blocks[a].h > blocks[b].h; });
  Atlas best;
  best.charts.resize(blocks.size());
  double best_area = std::numeric_limits<double>::infinity();
  std::vector<Placement> at(blocks.size());
  const double side = std::sqrt(area);
  for (int i = 0; i <= 40; ++i) {
    const auto width =
        std::max(widest, static_cast<std::int64_t>(std::ceil(side * (0.8 + 0.02 * i))) + g);
    std::int64_t used = 0;
    const std::int64_t height = shelve(blocks, order, width, g, at, used) + g;
    const std::int64_t w = std::max<std::int64_t>(used + g, 1), h = std::max<std::int64_t>(height, 1);
    const double a = static_cast<double>(w) * static_cast<double>(h);
    const bool balanced = std::max(w, h) <= 2 * std::min(w, h);
    if ((balanced || best.width == 0) && a < best_area) {
      best_area = a;
      best.width = w;
      best.height = h;
      best.charts = at;
    }
  }
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return best;
}

std::string check_atlas(const std::vector<chart::ChartRectangle>& rectangles, const Atlas& atlas) {
  if (atlas.charts.size() != rectangles.size()) return "the atlas does not place every chart";
  struct Box {
    std::int64_t x0, y0, x1, y1;
    std::size_t id;
  };
  std::vector<Box> boxes;
  for (std::size_t k = 0; k < rectangles.size(); ++k) {
    const Placement& p = atlas.charts[k];
    const auto size = block_size(p, rectangles[k]);
    const Box b{p.x, p.y, p.x + size[0], p.y + size[1], k};
    if (b.x0 < 0 || b.y0 < 0 || b.x1 > atlas.width || b.y1 > atlas.height)
      return fmt::format("chart {}'s block leaves the {}x{} atlas", k, atlas.width, atlas.height);
    boxes.push_back(b);
  }
  // Sweep along x: only boxes whose x ranges overlap are compared.
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.x0 < b.x0; });
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size() && boxes[j].x0 < boxes[i].x1; ++j)
      if (boxes[j].y0 < boxes[i].y1 && boxes[i].y0 < boxes[j].y1)
        return fmt::format("the blocks of charts {} and {} overlap", boxes[i].id, boxes[j].id);
  return {};
}

std::vector<std::array<Eigen::Vector2d, 3>> atlas_uv(const chart::ChartSet& charts,
                                                      const Atlas& atlas) {
  std::vector<std::array<Eigen::Vector2d, 3>> out(charts.corner_uv.size());
  const double W = static_cast<double>(atlas.width), H = static_cast<double>(atlas.height);
  for (std::size_t f = 0; f < out.size(); ++f) {
    const Index k = charts.clustering.face_cluster[f];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector2d q =
          atlas_position(atlas.charts[k], charts.rectangles[k], charts.corner_uv[f][c]);
      out[f][c] = {(q.x() + 0.5) / W, (q.y() + 0.5) / H};
    }
  }
  return out;
}

Metrics metrics(const chart::ChartSet& charts, const Atlas& atlas) {
  Metrics m;
  const chart::StretchSummary s = chart::chart_stretch(charts);
  m.stretch_efficiency = s.efficiency;
  m.l2_stretch = s.l2;
  m.max_stretch = s.max_linf;
  double used = 0.0;
  for (const chart::ChartRectangle& r : charts.rectangles)
    used += static_cast<double>(r.width) * static_cast<double>(r.height);
  const double total = static_cast<double>(atlas.width) * static_cast<double>(atlas.height);
  m.packing_efficiency = total > 0.0 ? used / total : 0.0;
  m.texture_efficiency = m.stretch_efficiency * m.packing_efficiency;
  return m;
}

}  // namespace rectatlas::atlas
