// Packing benchmark (issue 5): packing efficiency and time of atlas::pack against the shelf
// packer it replaced and against stb_rect_pack's skyline, on the charts of every shared mesh
// at --resolution 1024 and 2048. Prints Markdown tables for BENCHMARKS.md.
//   build/release/bench/bench_pack [--resolution N]... [--repeat N] [--rectangles DIR]
// Phase I and II take minutes on all shared meshes; --rectangles DIR keeps each mesh's chart
// sizes in DIR/MESH_RES.txt (written when missing, read when present) so that packer changes can
// be measured in seconds. The sizes depend on Phase I and II only, never on the packer.

#include <rectatlas/atlas.h>
#include <rectatlas/chart.h>
#include <rectatlas/io.h>

#define STBRP_STATIC
#define STB_RECT_PACK_IMPLEMENTATION
#include <stb_rect_pack.h>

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

// stb_rect_pack (skyline, best fit, no rotation) into W × H bins: for seven aspects from 1:2 to
// 2:1, a binary search of the smallest bin it fills, keeping the smallest bounding box.
Packed stb_pack(const Rectangles& rs) {
  double area = 0.0;
  for (const auto& r : rs) area += static_cast<double>((r.width + 1) * (r.height + 1));
  std::vector<stbrp_rect> rects(rs.size());
  const auto fits = [&](int w, int h, Packed& box) {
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
  Packed best;
  for (const double aspect : {0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0}) {
    double lo = 1.0, hi = 2.0;  // scale of the bin's area over the block area
    Packed box;
    const auto bin = [&](double s) {
      return std::array<int, 2>{static_cast<int>(std::ceil(std::sqrt(area * s * aspect))),
                                static_cast<int>(std::ceil(std::sqrt(area * s / aspect)))};
    };
    while (!fits(bin(hi)[0], bin(hi)[1], box)) hi *= 1.5;
    for (int i = 0; i < 12; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (fits(bin(mid)[0], bin(mid)[1], box)) hi = mid;
      else lo = mid;
    }
    fits(bin(hi)[0], bin(hi)[1], box);
    if (std::max(box.width, box.height) > 2 * std::min(box.width, box.height)) continue;
    if (best.width == 0 || box.width * box.height < best.width * best.height) best = box;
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
                    : std::filesystem::path(cache) /
                          (std::filesystem::path(file).stem().string() + "_" +
                           std::to_string(resolution) + ".txt");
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
        "\nPacking at --resolution %d: PE (W×H) of the shelf packer, stb_rect_pack and "
        "atlas::pack (default options), fastest of %d runs\n\n"
        "| mesh | charts | shelf | stb skyline | atlas::pack | shelf ms | stb ms | pack ms | "
        "square | square, power of two | gutter 2 | no rotation |\n"
        "|---|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n",
        resolution, repeat);
    for (const char* file : meshes) {
      const Rectangles rs = chart_rectangles(file, resolution, cache);
      Packed shelf, stb;
      atlas::Atlas packed;
      const double t_shelf = time_ms(repeat, [&] { shelf = shelf_pack(rs); });
      const double t_stb = time_ms(repeat, [&] { stb = stb_pack(rs); });
      const double t_pack = time_ms(repeat, [&] { packed = atlas::pack(rs); });
      const auto pe = [&](const atlas::PackOptions& o) {
        const atlas::Atlas a = atlas::pack(rs, o);
        const std::string problem = atlas::check_atlas(rs, a);
        if (!problem.empty()) std::printf("INVALID: %s\n", problem.c_str());
        return packing_efficiency(rs, {a.width, a.height});
      };
      atlas::PackOptions square, pot, gutter, fixed;
      square.square = true;
      pot.square = pot.power_of_two = true;
      gutter.gutter = 2;
      fixed.allow_rotation = false;
      const std::string problem = atlas::check_atlas(rs, packed);
      std::printf(
          "| %s | %zu | %.3f (%s) | %.3f (%s) | **%.3f** (%s) | %.2f | %.2f | %.2f | %.3f | %.3f "
          "| %.3f | %.3f |%s\n",
          std::filesystem::path(file).stem().c_str(), rs.size(), packing_efficiency(rs, shelf),
          size(shelf.width, shelf.height).c_str(), packing_efficiency(rs, stb),
          size(stb.width, stb.height).c_str(),
          packing_efficiency(rs, {packed.width, packed.height}),
          size(packed.width, packed.height).c_str(), t_shelf, t_stb, t_pack, pe(square), pe(pot),
          pe(gutter), pe(fixed), problem.empty() ? "" : (" INVALID: " + problem).c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
