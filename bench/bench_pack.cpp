// Packing benchmark (issue 5): packing efficiency and time of atlas::pack against the shelf
// packer it replaced, stb_rect_pack's skyline, MaxRects alone and Burke et al.'s best-fit
// skyline alone (the two building blocks of atlas::pack), on the charts of every shared mesh
// at --resolution 1024 and 2048; then PE under the packing options. Prints Markdown tables for
// BENCHMARKS.md.
//   build/release/bench/bench_pack [--resolution N]... [--repeat N] [--rectangles DIR]
// Phase I and II take minutes on all shared meshes; --rectangles DIR keeps each mesh's chart
// sizes in DIR/MESH_RES.txt (written when missing, read when present) so that packer changes can
// be measured in seconds. The sizes depend on Phase I and II only, never on the packer.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/io/read.h>

#define STBRP_STATIC
#define STB_RECT_PACK_IMPLEMENTATION
#include <stb_rect_pack.h>

#include "atlas/maxrects.h"
#include "atlas/skyline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace {

using namespace rectatlas;
using Clock = std::chrono::steady_clock;
using Rectangles = std::vector<chart::ChartRectangle>;

struct Packed {
  std::int64_t width = 0, height = 0;
};

double packing_efficiency(const Rectangles& rs, const Packed& p) {
  double used = 0.0;
  for (const auto& r : rs) used += static_cast<double>(r.width) * static_cast<double>(r.height);
  return used / (static_cast<double>(p.width) * static_cast<double>(p.height));
}

// The packer atlas::pack used before issue 5: blocks by height, tallest first, on shelves;
// 41 shelf widths from 0.8 to 1.6 × the square root of the block area, the smallest W·H with W
// and H within a factor 2.
Packed shelf_pack(const Rectangles& rs) {
  struct Block {
    std::int64_t w, h;
  };
  std::vector<Block> blocks;
  double area = 0.0;
  std::int64_t widest = 1;
  for (const auto& r : rs) {
    blocks.push_back({r.width + 1, r.height + 1});
    area += static_cast<double>(blocks.back().w * blocks.back().h);
    widest = std::max(widest, blocks.back().w);
  }
  std::vector<std::size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return blocks[a].h > blocks[b].h; });
  Packed best;
  double best_area = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 40; ++i) {
    const auto width =
        std::max(widest, static_cast<std::int64_t>(std::ceil(std::sqrt(area) * (0.8 + 0.02 * i))));
    std::int64_t x = 0, y = 0, shelf = 0, used = 0;
    for (std::size_t k : order) {
      if (x > 0 && x + blocks[k].w > width) {
        x = 0;
        y += shelf;
        shelf = 0;
      }
      x += blocks[k].w;
      shelf = std::max(shelf, blocks[k].h);
      used = std::max(used, x);
    }
    const std::int64_t w = used, h = y + shelf;
    const bool balanced = std::max(w, h) <= 2 * std::min(w, h);
    if ((balanced || best.width == 0) && static_cast<double>(w * h) < best_area) {
      best_area = static_cast<double>(w * h);
      best = {w, h};
    }
  }
  return best;
}

bool balanced(const Packed& p) {
  return std::max(p.width, p.height) <= 2 * std::min(p.width, p.height);
}

// For each bin aspect, a binary search (`steps` halvings from [1, hi]) of the smallest bin area,
// as a multiple of the blocks' area, that `fits(w, h, box)` fills; the smallest balanced
// bounding box found wins.
template <class Fits>
Packed smallest_bin(double area, const std::vector<double>& aspects, double hi0, int steps,
                    const Fits& fits) {
  Packed best;
  for (const double aspect : aspects) {
    const auto bin = [&](double s) {
      return std::array<std::int64_t, 2>{
          static_cast<std::int64_t>(std::ceil(std::sqrt(area * s * aspect))),
          static_cast<std::int64_t>(std::ceil(std::sqrt(area * s / aspect)))};
    };
    double lo = 1.0, hi = hi0;
    Packed box;
    while (!fits(bin(hi)[0], bin(hi)[1], box)) hi *= 1.5;
    for (int step = 0; step < steps; ++step) {
      const double mid = 0.5 * (lo + hi);
      if (fits(bin(mid)[0], bin(mid)[1], box))
        hi = mid;
      else
        lo = mid;
    }
    fits(bin(hi)[0], bin(hi)[1], box);
    if (balanced(box) && (best.width == 0 || box.width * box.height < best.width * best.height))
      best = box;
  }
  return best;
}

// stb_rect_pack (skyline, best fit, no rotation) into W × H bins: for seven aspects from 1:2 to
// 2:1, a binary search of the smallest bin it fills, keeping the smallest bounding box.
Packed stb_pack(const Rectangles& rs) {
  double area = 0.0;
  for (const auto& r : rs) area += static_cast<double>((r.width + 1) * (r.height + 1));
  std::vector<stbrp_rect> rects(rs.size());
  const auto fits = [&](std::int64_t w64, std::int64_t h64, Packed& box) {
    const int w = static_cast<int>(w64), h = static_cast<int>(h64);
    std::vector<stbrp_node> nodes(static_cast<std::size_t>(w));
    stbrp_context ctx;
    stbrp_init_target(&ctx, w, h, nodes.data(), w);
    stbrp_setup_heuristic(&ctx, STBRP_HEURISTIC_Skyline_BF_sortHeight);
    for (std::size_t k = 0; k < rs.size(); ++k) {
      rects[k].id = static_cast<int>(k);
      rects[k].w = static_cast<int>(rs[k].width + 1);
      rects[k].h = static_cast<int>(rs[k].height + 1);
    }
    if (stbrp_pack_rects(&ctx, rects.data(), static_cast<int>(rects.size())) == 0) return false;
    box = {};
    for (const auto& r : rects) {
      box.width = std::max<std::int64_t>(box.width, r.x + r.w);
      box.height = std::max<std::int64_t>(box.height, r.y + r.h);
    }
    return true;
  };
  return smallest_bin(area, {0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0}, 2.0, 12, fits);
}

Packed bounding_box(const std::vector<atlas::detail::Box>& boxes) {
  Packed p;
  for (const auto& b : boxes) {
    p.width = std::max(p.width, b.x + b.w);
    p.height = std::max(p.height, b.y + b.h);
  }
  return p;
}

std::vector<atlas::detail::BlockSize> blocks_of(const Rectangles& rs) {
  std::vector<atlas::detail::BlockSize> out;
  for (const auto& r : rs) out.push_back({r.width + 1, r.height + 1});
  return out;
}

// MaxRects alone, with rotation: the area order with best short side, best area and
// bottom-left, in bins of nine aspects from 1:2 to 2:1, each bisected on its area.
Packed maxrects_pack(const Rectangles& rs) {
  using atlas::detail::FitRule;
  const auto blocks = blocks_of(rs);
  double area = 0.0;
  for (const auto& b : blocks) area += static_cast<double>(b.w * b.h);
  std::vector<std::size_t> order(blocks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return blocks[a].w * blocks[a].h > blocks[b].w * blocks[b].h;
  });
  std::vector<atlas::detail::Box> boxes(blocks.size());
  const auto fits = [&](std::int64_t w, std::int64_t h, Packed& box) {
    for (const FitRule rule : {FitRule::kBestShortSide, FitRule::kBestArea, FitRule::kBottomLeft}) {
      atlas::detail::MaxRectsBin bin(w, h);
      bool all = true;
      for (std::size_t k : order) {
        const auto b = bin.insert(blocks[k].w, blocks[k].h, true, rule);
        if (!b) {
          all = false;
          break;
        }
        boxes[k] = *b;
      }
      if (all) {
        box = bounding_box(boxes);
        return true;
      }
    }
    return false;
  };
  std::vector<double> aspects;
  for (int i = -4; i <= 4; ++i) aspects.push_back(std::pow(2.0, i / 4.0));
  return smallest_bin(area, aspects, 1.5, 10, fits);
}

// Burke et al.'s best-fit skyline as published (against the taller neighbour, no flatness
// slack, no tower fix), 1200 strip widths as atlas::pack spreads them.
Packed burke_pack(const Rectangles& rs) {
  const auto blocks = blocks_of(rs);
  double area = 0.0;
  for (const auto& b : blocks) area += static_cast<double>(b.w * b.h);
  atlas::detail::SkylineOptions o;
  o.lower_tops = false;
  atlas::detail::SkylinePacker packer(blocks, o);
  std::vector<atlas::detail::Box> boxes;
  Packed best;
  const double lo = std::sqrt(area / 2.0), hi = std::sqrt(area * 2.0 / 0.85);
  for (int i = 0; i < 1200; ++i) {
    const auto w = static_cast<std::int64_t>(std::ceil(lo + (hi - lo) * (i + 0.5) / 1200));
    if (packer.pack(w, boxes) < 0) continue;
    const Packed box = bounding_box(boxes);
    if (balanced(box) && (best.width == 0 || box.width * box.height < best.width * best.height))
      best = box;
  }
  return best;
}

// The fastest of `repeat` runs, in milliseconds.
double time_ms(int repeat, const std::function<void()>& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < repeat; ++i) {
    const auto t = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t).count());
  }
  return best;
}

Rectangles chart_rectangles(const std::string& file, int resolution, const std::string& cache) {
  const std::filesystem::path stored =
      cache.empty() ? std::filesystem::path()
                    : std::filesystem::path(cache) / (std::filesystem::path(file).stem().string() +
                                                      "_" + std::to_string(resolution) + ".txt");
  Rectangles rs;
  if (!cache.empty() && std::filesystem::exists(stored)) {
    std::ifstream in(stored);
    chart::ChartRectangle r;
    while (in >> r.width >> r.height) rs.push_back(r);
    return rs;
  }
  const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + file).mesh;
  chart::ChartOptions o;
  o.resolution = resolution;
  rs = chart::parameterize(mesh, cluster::cluster(mesh), o).rectangles;
  if (!cache.empty()) {
    std::filesystem::create_directories(cache);
    std::ofstream out(stored);
    for (const auto& r : rs) out << r.width << ' ' << r.height << '\n';
  }
  return rs;
}

std::string size(std::int64_t w, std::int64_t h) {
  return std::to_string(w) + "×" + std::to_string(h);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> resolutions;
  int repeat = 5;
  std::string cache;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--resolution") == 0 && i + 1 < argc)
      resolutions.push_back(std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--rectangles") == 0 && i + 1 < argc)
      cache = argv[++i];
  }
  if (resolutions.empty()) resolutions = {1024, 2048};
  const char* meshes[] = {"stanford-bunny.obj", "horse.obj",  "gargoyle.obj",
                          "dragon.obj",         "feline.obj", "demosthenes-low-res.obj",
                          "fandisk.obj",        "spot.obj"};
  for (const int resolution : resolutions) {
    std::printf(
        "\nPacking at --resolution %d: PE (W×H); times are the fastest of %d runs\n\n"
        "| mesh | charts | shelf (before) | stb_rect_pack | MaxRects alone | Burke skyline "
        "alone | **atlas::pack** | shelf ms | stb ms | MaxRects ms | Burke ms | pack ms |\n"
        "|---|---:|---|---|---|---|---|---:|---:|---:|---:|---:|\n",
        resolution, repeat);
    struct Row {
      std::string name;
      Rectangles rs;
    };
    std::vector<Row> rows;
    for (const char* file : meshes) {
      Row row{std::filesystem::path(file).stem().string(),
              chart_rectangles(file, resolution, cache)};
      const Rectangles& rs = row.rs;
      Packed shelf, stb, maxrects, burke;
      atlas::Atlas packed;
      const double t_shelf = time_ms(repeat, [&] { shelf = shelf_pack(rs); });
      const double t_stb = time_ms(repeat, [&] { stb = stb_pack(rs); });
      const double t_maxrects = time_ms(repeat, [&] { maxrects = maxrects_pack(rs); });
      const double t_burke = time_ms(repeat, [&] { burke = burke_pack(rs); });
      const double t_pack = time_ms(repeat, [&] { packed = atlas::pack(rs); });
      const std::string problem = atlas::check_atlas(rs, packed);
      const auto cell = [&](const Packed& p) {
        char text[64];
        std::snprintf(text, sizeof text, "%.3f (%s)", packing_efficiency(rs, p),
                      size(p.width, p.height).c_str());
        return std::string(text);
      };
      std::printf(
          "| %s | %zu | %s | %s | %s | %s | **%s** | %.2f | %.2f | %.2f | %.2f | %.2f |%s\n",
          row.name.c_str(), rs.size(), cell(shelf).c_str(), cell(stb).c_str(),
          cell(maxrects).c_str(), cell(burke).c_str(), cell({packed.width, packed.height}).c_str(),
          t_shelf, t_stb, t_maxrects, t_burke, t_pack,
          problem.empty() ? "" : (" INVALID: " + problem).c_str());
      std::fflush(stdout);
      rows.push_back(std::move(row));
    }
    std::printf(
        "\natlas::pack options at --resolution %d: PE (per chart: Σ w·h / Σ texture areas)\n\n"
        "| mesh | default | square | power of two | square, power of two | gutter 2 | no "
        "rotation | max aspect 1.25 | per-chart textures |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
        resolution);
    for (const Row& row : rows) {
      std::vector<atlas::PackOptions> variants(8);
      variants[1].square = true;
      variants[2].power_of_two = true;
      variants[3].square = variants[3].power_of_two = true;
      variants[4].gutter = 2;
      variants[5].allow_rotation = false;
      variants[6].max_aspect = 1.25;
      variants[7].per_chart = true;
      std::printf("| %s |", row.name.c_str());
      for (const atlas::PackOptions& o : variants) {
        const atlas::Atlas a = atlas::pack(row.rs, o);
        double used = 0.0, total = 0.0;
        for (const auto& r : row.rs) used += static_cast<double>(r.width * r.height);
        for (const auto& t : a.textures) total += static_cast<double>(t.width * t.height);
        const std::string problem = atlas::check_atlas(row.rs, a);
        std::printf(" %.3f%s |", used / total, problem.empty() ? "" : " INVALID");
      }
      std::printf("\n");
    }
  }
  return 0;
}
