// atlas::pack (issue 5): every block inside its texture and apart from the others, checked by
// painting pixel grids rather than by check_atlas; what square, power_of_two, max_aspect,
// gutter, allow_rotation and per_chart promise; known answers; rotated and per-texture UVs;
// determinism; bad options; and the CLI's packing flags through the independent checker.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "atlas_checker.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;
using atlas::Atlas;
using atlas::PackOptions;
using chart::ChartRectangle;

ChartRectangle rect(std::int64_t w, std::int64_t h) {
  ChartRectangle r;
  r.width = w;
  r.height = h;
  return r;
}

// Sizes from a fixed linear congruential sequence: mostly similar charts, a few thin or tiny.
std::vector<ChartRectangle> charts(std::size_t n, std::uint32_t seed, std::int64_t scale = 40) {
  std::vector<ChartRectangle> out;
  std::uint32_t s = seed;
  const auto next = [&] {
    s = s * 1664525u + 1013904223u;
    return static_cast<std::int64_t>(s >> 8);
  };
  for (std::size_t k = 0; k < n; ++k) {
    std::int64_t w = scale / 2 + next() % scale, h = scale / 2 + next() % scale;
    if (k % 7 == 3) h = 1 + next() % 4;       // thin
    if (k % 11 == 5) w = h = 1 + next() % 3;  // tiny
    out.push_back(rect(w, h));
  }
  return out;
}

bool power_of_two(std::int64_t n) { return n > 0 && (n & (n - 1)) == 0; }

// Paints every chart's block into a grid per texture (rotated blocks are (h+1) x (w+1)) and
// checks, without check_atlas, that blocks stay inside their texture, never share a pixel and
// keep `gutter` empty pixels from each other and from the texture's edges.
void expect_valid(const std::vector<ChartRectangle>& rs, const Atlas& a, int gutter) {
  ASSERT_EQ(a.charts.size(), rs.size());
  ASSERT_FALSE(a.textures.empty());
  std::vector<std::vector<int>> grid;
  std::int64_t widest = 0, tallest = 0;
  for (const auto& t : a.textures) {
    ASSERT_GE(t.width, 1);
    ASSERT_GE(t.height, 1);
    ASSERT_LE(t.width * t.height, 1 << 24) << "too large to paint";
    grid.emplace_back(static_cast<std::size_t>(t.width * t.height), -1);
    widest = std::max(widest, t.width);
    tallest = std::max(tallest, t.height);
  }
  EXPECT_EQ(a.width, widest);
  EXPECT_EQ(a.height, tallest);
  for (std::size_t k = 0; k < rs.size(); ++k) {
    const atlas::Placement& p = a.charts[k];
    ASSERT_LT(p.texture, a.textures.size()) << "chart " << k;
    const std::int64_t W = a.textures[p.texture].width, H = a.textures[p.texture].height;
    const std::int64_t bw = p.rotated ? rs[k].height + 1 : rs[k].width + 1;
    const std::int64_t bh = p.rotated ? rs[k].width + 1 : rs[k].height + 1;
    // The block grown by the gutter must stay inside and meet no other block.
    const std::int64_t g = gutter;
    ASSERT_GE(p.x - g, 0) << "chart " << k;
    ASSERT_GE(p.y - g, 0) << "chart " << k;
    ASSERT_LE(p.x + bw + g, W) << "chart " << k;
    ASSERT_LE(p.y + bh + g, H) << "chart " << k;
    std::vector<int>& cells = grid[p.texture];
    for (std::int64_t y = p.y; y < p.y + bh; ++y)
      for (std::int64_t x = p.x; x < p.x + bw; ++x) {
        int& c = cells[static_cast<std::size_t>(y * W + x)];
        ASSERT_EQ(c, -1) << "charts " << c << " and " << k << " share pixel " << x << "," << y;
        c = static_cast<int>(k);
      }
  }
  if (gutter == 0) return;
  for (std::size_t k = 0; k < rs.size(); ++k) {
    const atlas::Placement& p = a.charts[k];
    const std::int64_t W = a.textures[p.texture].width;
    const std::int64_t bw = p.rotated ? rs[k].height + 1 : rs[k].width + 1;
    const std::int64_t bh = p.rotated ? rs[k].width + 1 : rs[k].height + 1;
    const std::vector<int>& cells = grid[p.texture];
    for (std::int64_t y = p.y - gutter; y < p.y + bh + gutter; ++y)
      for (std::int64_t x = p.x - gutter; x < p.x + bw + gutter; ++x) {
        const int c = cells[static_cast<std::size_t>(y * W + x)];
        ASSERT_TRUE(c == -1 || c == static_cast<int>(k))
            << "chart " << c << " lies within the gutter of chart " << k;
      }
  }
}

TEST(Pack, EveryOptionGivesAValidPackingThatKeepsItsPromises) {
  std::vector<PackOptions> variants(8);
  variants[1].square = true;
  variants[2].power_of_two = true;
  variants[3].square = variants[3].power_of_two = true;
  variants[4].allow_rotation = false;
  variants[5].gutter = 3;
  variants[6].max_aspect = 1.25;
  variants[7].gutter = 2;
  variants[7].power_of_two = true;
  for (const std::size_t n : {1u, 2u, 5u, 37u, 200u})
    for (std::size_t v = 0; v < variants.size(); ++v) {
      SCOPED_TRACE("n " + std::to_string(n) + ", variant " + std::to_string(v));
      const PackOptions& o = variants[v];
      const auto rs = charts(n, static_cast<std::uint32_t>(n * 31 + v));
      const Atlas a = atlas::pack(rs, o);
      expect_valid(rs, a, o.gutter);
      EXPECT_EQ(atlas::check_atlas(rs, a), "");
      ASSERT_EQ(a.textures.size(), 1U);
      for (const auto& p : a.charts) EXPECT_EQ(p.texture, 0U);
      if (o.square) {
        EXPECT_EQ(a.width, a.height);
      }
      if (o.power_of_two) {
        EXPECT_TRUE(power_of_two(a.width)) << a.width;
        EXPECT_TRUE(power_of_two(a.height)) << a.height;
      }
      if (!o.square) {
        EXPECT_LE(static_cast<double>(std::max(a.width, a.height)),
                  o.max_aspect * static_cast<double>(std::min(a.width, a.height)) + 1e-9)
            << a.width << "x" << a.height;
      }
      if (!o.allow_rotation) {
        for (const auto& p : a.charts) EXPECT_FALSE(p.rotated);
      }
    }
}

TEST(Pack, ManyChartsPackDenselyAndRotationHelps) {
  const auto rs = charts(150, 7);
  double used = 0.0;
  for (const auto& r : rs) used += static_cast<double>(r.width * r.height);
  const Atlas a = atlas::pack(rs);
  const double pe = used / static_cast<double>(a.width * a.height);
  EXPECT_GT(pe, 0.85) << a.width << "x" << a.height;
  std::size_t rotated = 0;
  for (const auto& p : a.charts) rotated += p.rotated ? 1 : 0;
  EXPECT_GT(rotated, 0U);
}

TEST(Pack, KnownAnswers) {
  // Four 9x9 charts (10x10 blocks) fill a 20x20 atlas: PE = 4·81 / 400.
  const std::vector<ChartRectangle> four(4, rect(9, 9));
  Atlas a = atlas::pack(four);
  EXPECT_EQ(a.width, 20);
  EXPECT_EQ(a.height, 20);
  std::vector<std::array<std::int64_t, 2>> corners;
  for (const auto& p : a.charts) corners.push_back({p.x, p.y});
  std::sort(corners.begin(), corners.end());
  EXPECT_EQ(corners,
            (std::vector<std::array<std::int64_t, 2>>{{0, 0}, {0, 10}, {10, 0}, {10, 10}}));
  // With a one-texel gutter: 1 + 10 + 1 + 10 + 1.
  PackOptions o;
  o.gutter = 1;
  a = atlas::pack(four, o);
  EXPECT_EQ(a.width, 23);
  EXPECT_EQ(a.height, 23);
  // Powers of two: 32x16 cannot take four 10x10 blocks (three per row, one row), 32x32 can.
  o = {};
  o.power_of_two = true;
  a = atlas::pack(four, o);
  EXPECT_EQ(a.width, 32);
  EXPECT_EQ(a.height, 32);
  // One chart: its block, 6x4 (within the aspect bound 2).
  a = atlas::pack({rect(5, 3)});
  EXPECT_EQ(a.width, 6);
  EXPECT_EQ(a.height, 4);
  // No chart at all.
  a = atlas::pack({});
  EXPECT_TRUE(a.charts.empty());
  EXPECT_EQ(atlas::check_atlas({}, a), "");
}

TEST(Pack, RotationFindsTheSmallerSquare) {
  // Four 10x20 blocks: in a 30x30 square three stand side by side and the fourth lies on top,
  // turned; upright only, no square under 40x40 takes them (two rows of 20).
  const std::vector<ChartRectangle> four(4, rect(9, 19));
  PackOptions o;
  o.square = true;
  Atlas a = atlas::pack(four, o);
  expect_valid(four, a, 0);
  EXPECT_EQ(a.width, 30);
  EXPECT_EQ(a.height, 30);
  std::size_t rotated = 0;
  for (const auto& p : a.charts) rotated += p.rotated ? 1 : 0;
  EXPECT_GE(rotated, 1U);
  o.allow_rotation = false;
  a = atlas::pack(four, o);
  expect_valid(four, a, 0);
  EXPECT_EQ(a.width, 40);
  for (const auto& p : a.charts) EXPECT_FALSE(p.rotated);
}

TEST(Pack, PerChartTextures) {
  const auto rs = charts(30, 3);
  PackOptions o;
  o.per_chart = true;
  Atlas a = atlas::pack(rs, o);
  expect_valid(rs, a, 0);
  EXPECT_EQ(atlas::check_atlas(rs, a), "");
  ASSERT_EQ(a.textures.size(), rs.size());
  for (std::size_t k = 0; k < rs.size(); ++k) {
    EXPECT_EQ(a.charts[k].texture, k);
    EXPECT_FALSE(a.charts[k].rotated);
    EXPECT_EQ(a.charts[k].x, 0);
    EXPECT_EQ(a.textures[k].width, rs[k].width + 1);
    EXPECT_EQ(a.textures[k].height, rs[k].height + 1);
  }
  o.gutter = 2;
  o.square = o.power_of_two = true;
  a = atlas::pack(rs, o);
  expect_valid(rs, a, 2);
  EXPECT_EQ(atlas::check_atlas(rs, a), "");
  for (std::size_t k = 0; k < rs.size(); ++k) {
    const auto& t = a.textures[k];
    EXPECT_EQ(t.width, t.height);
    EXPECT_TRUE(power_of_two(t.width)) << t.width;
    EXPECT_GE(t.width, std::max(rs[k].width, rs[k].height) + 1 + 4);
    EXPECT_LT(t.width, 2 * (std::max(rs[k].width, rs[k].height) + 1 + 4));
    EXPECT_EQ(a.charts[k].x, 2);
    EXPECT_EQ(a.charts[k].y, 2);
  }
  // Side by side for the pictures: one texture, every chart where its texture went.
  const Atlas one = atlas::side_by_side(a);
  ASSERT_EQ(one.textures.size(), 1U);
  EXPECT_EQ(atlas::check_atlas(rs, one), "");
  expect_valid(rs, one, 2);
}

TEST(Pack, Deterministic) {
  const auto rs = charts(120, 11);
  for (const bool square : {false, true}) {
    PackOptions o;
    o.square = square;
    const Atlas a = atlas::pack(rs, o), b = atlas::pack(rs, o);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    for (std::size_t k = 0; k < rs.size(); ++k) {
      EXPECT_EQ(a.charts[k].x, b.charts[k].x);
      EXPECT_EQ(a.charts[k].y, b.charts[k].y);
      EXPECT_EQ(a.charts[k].rotated, b.charts[k].rotated);
    }
  }
}

TEST(Pack, BadOptionsAndRectanglesAreRejected) {
  const auto rs = charts(5, 1);
  PackOptions o;
  o.gutter = -1;
  EXPECT_THROW(atlas::pack(rs, o), UsageError);
  o = {};
  o.gutter = (1 << 24) + 1;
  EXPECT_THROW(atlas::pack(rs, o), UsageError);
  for (const double aspect : {0.5, 0.0, -2.0, std::numeric_limits<double>::infinity(),
                              std::numeric_limits<double>::quiet_NaN()}) {
    o = {};
    o.max_aspect = aspect;
    EXPECT_THROW(atlas::pack(rs, o), UsageError) << aspect;
  }
  EXPECT_THROW(atlas::pack({rect(0, 4)}), UsageError);
  EXPECT_THROW(atlas::pack({rect(4, -1)}), UsageError);
  EXPECT_THROW(atlas::pack({rect(std::int64_t{1} << 25, 4)}), UsageError);
  try {
    atlas::pack({rect(3, 3), rect(3, 0)});
    ADD_FAILURE() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("chart 1"), std::string::npos) << e.what();
  }
}

TEST(Pack, CheckAtlasFindsBrokenPackings) {
  const std::vector<ChartRectangle> rs = {rect(4, 4), rect(4, 2)};
  Atlas a;
  a.width = 10;
  a.height = 5;
  a.textures = {{10, 5}};
  a.charts = {{0, 0, false, 0}, {5, 0, false, 0}};
  EXPECT_EQ(atlas::check_atlas(rs, a), "");
  a.charts[1].x = 4;  // shares column 4 with chart 0
  EXPECT_NE(atlas::check_atlas(rs, a), "");
  a.charts[1] = {5, 0, true, 0};  // turned: 3 x 5 pixels, fits
  EXPECT_EQ(atlas::check_atlas(rs, a), "");
  a.charts[1] = {8, 0, true, 0};  // turned, leaves the atlas
  EXPECT_NE(atlas::check_atlas(rs, a), "");
  a.charts[1] = {5, 0, false, 1};  // a texture that does not exist
  EXPECT_NE(atlas::check_atlas(rs, a), "");
  a.textures = {{5, 5}, {5, 3}};
  a.charts = {{0, 0, false, 0}, {0, 0, false, 1}};  // same place, other texture
  a.width = 5;
  EXPECT_EQ(atlas::check_atlas(rs, a), "");
  a.width = 6;  // not the largest texture width
  EXPECT_NE(atlas::check_atlas(rs, a), "");
}

// A parameterized built-in shape, for what needs a whole chart set.
const chart::ChartSet& creature() {
  static const chart::ChartSet cs = [] {
    const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 3000);
    chart::ChartOptions o;
    o.resolution = 256;
    return chart::parameterize(mesh, cluster::cluster(mesh), o);
  }();
  return cs;
}

// Per face corner, the UV the texel convention of docs/architecture.md gives, written out here:
// unrotated sample (i, j) at pixel (x + i, y + j), turned at (x + h − j, y + i), pixel centres over
// the size of the chart's own texture.
void expect_uv_convention(const chart::ChartSet& cs, const Atlas& a) {
  const auto uv = atlas::atlas_uv(cs, a);
  ASSERT_EQ(uv.size(), cs.corner_uv.size());
  for (std::size_t f = 0; f < uv.size(); ++f) {
    const auto k = static_cast<std::size_t>(cs.clustering.face_cluster[f]);
    const atlas::Placement& p = a.charts[k];
    const double W = static_cast<double>(a.textures[p.texture].width);
    const double H = static_cast<double>(a.textures[p.texture].height);
    for (int c = 0; c < 3; ++c) {
      const double i = cs.corner_uv[f][c].x(), j = cs.corner_uv[f][c].y();
      const double h = static_cast<double>(cs.rectangles[k].height);
      const double px = p.rotated ? static_cast<double>(p.x) + h - j : static_cast<double>(p.x) + i;
      const double py = p.rotated ? static_cast<double>(p.y) + i : static_cast<double>(p.y) + j;
      ASSERT_NEAR(uv[f][c].x(), (px + 0.5) / W, 1e-12) << "face " << f;
      ASSERT_NEAR(uv[f][c].y(), (py + 0.5) / H, 1e-12) << "face " << f;
    }
  }
}

TEST(Pack, AtlasUvFollowsTheTexelConvention) {
  const chart::ChartSet& cs = creature();
  Atlas a = atlas::pack(cs.rectangles);
  expect_uv_convention(cs, a);
  // Every other chart turned, by hand, in a column wide enough for all of them.
  Atlas turned;
  std::int64_t y = 0, widest = 0;
  for (std::size_t k = 0; k < cs.rectangles.size(); ++k) {
    const bool rotated = k % 2 == 1;
    turned.charts.push_back({3, y, rotated, 0});
    const auto size = atlas::block_size(turned.charts.back(), cs.rectangles[k]);
    y += size[1];
    widest = std::max(widest, size[0] + 3);
  }
  turned.width = widest;
  turned.height = y;
  turned.textures = {{widest, y}};
  ASSERT_EQ(atlas::check_atlas(cs.rectangles, turned), "");
  expect_uv_convention(cs, turned);
  // A turned chart's lower-left corner sample (0, 0) sits at pixel (x + h, y).
  const auto uv = atlas::atlas_uv(cs, turned);
  for (std::size_t f = 0; f < uv.size(); ++f) {
    const auto k = static_cast<std::size_t>(cs.clustering.face_cluster[f]);
    if (k % 2 == 0) continue;
    for (int c = 0; c < 3; ++c)
      if (cs.corner_uv[f][c].isZero()) {
        EXPECT_DOUBLE_EQ(uv[f][c].x() * static_cast<double>(widest),
                         3.0 + static_cast<double>(cs.rectangles[k].height) + 0.5);
        EXPECT_DOUBLE_EQ(uv[f][c].y() * static_cast<double>(y),
                         static_cast<double>(turned.charts[k].y) + 0.5);
      }
  }
  PackOptions o;
  o.per_chart = true;
  o.gutter = 1;
  expect_uv_convention(cs, atlas::pack(cs.rectangles, o));
}

TEST(Pack, PerChartPackingEfficiency) {
  const chart::ChartSet& cs = creature();
  PackOptions o;
  o.per_chart = true;
  const atlas::Metrics m = atlas::metrics(cs, atlas::pack(cs.rectangles, o));
  double texels = 0.0, samples = 0.0;
  for (const auto& r : cs.rectangles) {
    texels += static_cast<double>(r.width * r.height);
    samples += static_cast<double>((r.width + 1) * (r.height + 1));
  }
  EXPECT_NEAR(m.packing_efficiency, texels / samples, 1e-12);
  EXPECT_NEAR(m.texture_efficiency, m.stretch_efficiency * m.packing_efficiency, 1e-12);
  const atlas::Metrics single = atlas::metrics(cs, atlas::pack(cs.rectangles));
  EXPECT_GT(m.packing_efficiency, single.packing_efficiency);
}

fs::path scratch(const std::string& name) { return test::scratch_dir("pack_" + name); }

TEST(PackCli, PackingFlagsThroughTheChecker) {
  const fs::path dir = scratch("cli");
  io::write_obj((dir / "creature.obj").string(),
                shapes::make_shape(shapes::Shape::kCreature, 3000));
  for (const std::string flags : {"", "--per-chart-textures", "--square --power-of-two",
                                  "--per-chart-textures --gutter 2 --power-of-two",
                                  "--no-rotation --gutter 1 --max-aspect 1.5"}) {
    SCOPED_TRACE("flags '" + flags + "'");
    const fs::path out = dir / "out";
    fs::remove_all(out);
    const test::CliRun run = test::run_cli("-q atlas '" + (dir / "creature.obj").string() +
                                           "' -o '" + out.string() + "' --resolution 256 " + flags);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const test::AtlasCheck c = test::check_atlas_output(out.string());
    std::string problems;
    for (const auto& v : c.violations) problems += "\n  " + v;
    EXPECT_TRUE(c.violations.empty()) << problems;
    std::ifstream in(out / "atlas.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto& textures = j["textures"];
    const auto& chart_list = j["charts"];
    const bool per_chart = flags.find("per-chart") != std::string::npos;
    ASSERT_EQ(textures.size(), per_chart ? chart_list.size() : 1U);
    for (const auto& ch : chart_list)
      EXPECT_EQ(ch["texture"].get<std::size_t>(), per_chart ? ch["id"].get<std::size_t>() : 0U);
    EXPECT_EQ(j["options"]["per_chart_textures"].get<bool>(), per_chart);
    const auto W = j["width"].get<std::int64_t>(), H = j["height"].get<std::int64_t>();
    if (flags.find("--square") != std::string::npos) {
      EXPECT_EQ(W, H);
    }
    if (flags.find("--power-of-two") != std::string::npos) {
      for (const auto& t : textures) {
        EXPECT_TRUE(power_of_two(t["width"].get<std::int64_t>()));
        EXPECT_TRUE(power_of_two(t["height"].get<std::int64_t>()));
      }
    }
    if (flags.find("--no-rotation") != std::string::npos) {
      for (const auto& ch : chart_list) EXPECT_FALSE(ch["rotated"].get<bool>());
      EXPECT_LE(static_cast<double>(std::max(W, H)), 1.5 * static_cast<double>(std::min(W, H)));
    }
    if (flags.empty()) {
      EXPECT_GT(c.packing_efficiency, 0.85);
    }
  }
  const test::CliRun bad = test::run_cli("-q atlas '" + (dir / "creature.obj").string() + "' -o '" +
                                             (dir / "bad").string() + "' --max-aspect 0.5",
                                         test::Capture::kStderr);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

}  // namespace
}  // namespace rectatlas
