// The baked checker texture and bilinear lookups in it.

#include <rectatlas/atlas/texture.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/parallel.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rectatlas::atlas {
namespace {

using Color = Eigen::Vector3f;

void check_inputs(const chart::ChartSet& cs, const Atlas& atlas, const GeometryImage& g,
                  const TextureOptions& o) {
  if (!(o.checker_texels > 0.0) || !std::isfinite(o.checker_texels))
    throw UsageError(
        fmt::format("checker texture: checker_texels {} must be > 0", o.checker_texels));
  if (!(o.tint >= 0.0 && o.tint <= 1.0) || !(o.dark >= 0.0 && o.dark <= 1.0))
    throw UsageError(
        fmt::format("checker texture: tint {} and dark {} must lie in 0..1", o.tint, o.dark));
  if (o.dilate < 0) throw UsageError(fmt::format("checker texture: dilate {} < 0", o.dilate));
  if (atlas.textures.size() > 1)
    throw UsageError(
        fmt::format("checker texture: the atlas has {} textures, not one", atlas.textures.size()));
  if (atlas.width < 1 || atlas.height < 1 || atlas.width > kMaxTextureSide ||
      atlas.height > kMaxTextureSide)
    throw UsageError(fmt::format("checker texture: a {}x{} atlas is outside 1..{} a side",
                                 atlas.width, atlas.height, kMaxTextureSide));
  if (const std::string problem = check_atlas(cs.rectangles, atlas); !problem.empty())
    throw UsageError("checker texture: the atlas is not of these charts: " + problem);
  if (!(cs.gamma > 0.0)) throw UsageError("checker texture: the chart set has no γ");
  if (g.width != atlas.width || g.height != atlas.height || g.positions.size() != g.mask.size() ||
      g.mask.size() != static_cast<std::size_t>(atlas.width * atlas.height))
    throw UsageError(fmt::format("checker texture: the geometry image is {}x{}, the atlas {}x{}",
                                 g.width, g.height, atlas.width, atlas.height));
}

Color decode(const std::uint8_t* p) {
  return {render::srgb8_to_linear(p[0]), render::srgb8_to_linear(p[1]),
          render::srgb8_to_linear(p[2])};
}

// One round of dilation: every unused pixel next to a used one (8-neighbourhood) takes their
// mean, computed from the previous round only, so the result does not depend on the scan order.
void dilate_once(render::Image& image) {
  // The new pixels are set after the scan: only the frontier changes, so no copy of the image.
  // Rows are scanned in parallel, each collecting its own writes.
  struct Write {
    int x;
    Color c;
  };
  std::vector<std::vector<Write>> writes(static_cast<std::size_t>(image.height));
  mesh::parallel_for(0, image.height, 1, [&](int y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.pixel(x, y)[3] != 0) continue;
      Color sum = Color::Zero();
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= image.width || ny >= image.height) continue;
          const std::uint8_t* p = image.pixel(nx, ny);
          if (p[3] == 0) continue;
          sum += decode(p);
          ++n;
        }
      if (n > 0) writes[static_cast<std::size_t>(y)].push_back({x, sum / static_cast<float>(n)});
    }
  });
  for (int y = 0; y < image.height; ++y)
    for (const Write& w : writes[static_cast<std::size_t>(y)])
      image.set(w.x, y, render::opaque_srgb8(w.c));
}

// The solid checker at p: 1 in light cells, 0 in dark ones (odd sum of cell coordinates), and
// antialiased: each axis contributes ±1 inside its cell, ramping through 0 over one texel
// (1/γ) centred on the cell planes, so the texture has no staircase at texel resolution.
float checker(const Eigen::Vector3d& p, const Eigen::Vector3d& origin, double cell,
              double cell_texels) {
  double s = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin[a]) / cell;
    const double n = std::floor(u), f = u - n;
    const double texels_to_plane = std::min(f, 1.0 - f) * cell_texels;
    // The cell's parity; fmod only for cells beyond what an int64 holds exactly.
    const bool even =
        std::abs(n) < 0x1p52 ? (static_cast<std::int64_t>(n) & 1) == 0 : std::fmod(n, 2.0) == 0.0;
    const double sign = even ? 1.0 : -1.0;
    s *= sign * std::min(1.0, 2.0 * texels_to_plane);
  }
  return static_cast<float>(0.5 + 0.5 * s);
}

}  // namespace

render::Image bake_checker_texture(const chart::ChartSet& cs, const Atlas& atlas,
                                   const GeometryImage& g, const TextureOptions& o) {
  check_inputs(cs, atlas, g, o);
  const int width = static_cast<int>(atlas.width), height = static_cast<int>(atlas.height);
  render::Image image(width, height, {255, 255, 255, 0});
  const double cell = o.checker_texels / cs.gamma;
  const mesh::BoundingBox box = mesh::bounding_box(cs.mesh);
  const Eigen::Vector3d origin = 0.5 * (box.min + box.max) + Eigen::Vector3d::Constant(0.25 * cell);
  const std::vector<Color> palette = render::distinct_colors(cs.rectangles.size());
  const float tint = static_cast<float>(o.tint), dark = static_cast<float>(o.dark);

  // Each chart writes only its own sample block (blocks do not overlap), so the charts are baked
  // in parallel with the same result for any number of threads.
  mesh::parallel_for(cs.rectangles.size(), 1, [&](std::size_t k) {
    const chart::ChartRectangle& r = cs.rectangles[k];
    const Color chart_tint = Color::Constant(1.0F - tint) + tint * palette[k];
    for (std::int64_t j = 0; j <= r.height; ++j)
      for (std::int64_t i = 0; i <= r.width; ++i) {
        const auto [x, y] = atlas_pixel(atlas.charts[k], r, i, j);
        const std::size_t at = g.index(x, y);
        if (g.mask[at] == 0) continue;
        const float light = checker(g.positions[at], origin, cell, o.checker_texels);
        const bool border = i == 0 || j == 0 || i == r.width || j == r.height;
        const Color base = border ? Color::Ones() : chart_tint;
        image.set(static_cast<int>(x), height - 1 - static_cast<int>(y),
                  render::opaque_srgb8(base * (dark + (1.0F - dark) * light)));
      }
  });
  for (int round = 0; round < o.dilate; ++round) dilate_once(image);
  return image;
}

Eigen::Vector3f sample_bilinear(const render::Image& texture, const Eigen::Vector2d& uv) {
  if (texture.empty()) return Color::Zero();
  const int w = texture.width, h = texture.height;
  // Atlas pixel coordinates with texel centres at integers, y up from the bottom row.
  const bool finite = uv.allFinite();  // NaN would make the integer conversions undefined
  const double px = finite ? uv.x() * w - 0.5 : 0.0, py = finite ? uv.y() * h - 0.5 : 0.0;
  const double fx0 = std::floor(px), fy0 = std::floor(py);
  const float fx = static_cast<float>(px - fx0), fy = static_cast<float>(py - fy0);
  const auto clamp_x = [w](double x) { return static_cast<int>(std::clamp(x, 0.0, w - 1.0)); };
  const auto clamp_y = [h](double y) { return static_cast<int>(std::clamp(y, 0.0, h - 1.0)); };
  const int x0 = clamp_x(fx0), x1 = clamp_x(fx0 + 1.0);
  const int y0 = clamp_y(fy0), y1 = clamp_y(fy0 + 1.0);
  const auto texel = [&](int x, int y) { return decode(texture.pixel(x, h - 1 - y)); };
  const Color bottom = (1.0F - fx) * texel(x0, y0) + fx * texel(x1, y0);
  const Color top = (1.0F - fx) * texel(x0, y1) + fx * texel(x1, y1);
  return (1.0F - fy) * bottom + fy * top;
}

}  // namespace rectatlas::atlas
