// Dye concentrations as light over a dark background (dye_picture.h gives the mapping).

#include "dye_picture.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace rectatlas::cli {

namespace {

constexpr std::int64_t kMaxSide = 16384;  // render::Image's int sides, as the render options

// Emitted intensity of a clamped concentration: the inverse of a 2.2 display gamma, so that the
// sRGB value of one dye rises about linearly with it.
constexpr float kGamma = 2.2f;

}  // namespace

render::Image dye_texture(const std::vector<float>& image, int channels, std::int64_t w,
                          std::int64_t h, const DyeColours& colours) {
  if (channels < 1 || channels > 3)
    throw UsageError(fmt::format("dye texture: {} dye channels, 1 to 3 can be drawn", channels));
  if (w < 1 || h < 1 || w > kMaxSide || h > kMaxSide)
    throw UsageError(
        fmt::format("dye texture: a {}x{} atlas is outside 1 .. {} a side", w, h, kMaxSide));
  const auto c = static_cast<std::size_t>(channels);
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (image.size() != pixels * c)
    throw UsageError(
        fmt::format("dye texture: the image holds {} floats, a {}x{} atlas of {} dyes "
                    "needs {}",
                    image.size(), w, h, channels, pixels * c));
  render::Image t(static_cast<int>(w), static_cast<int>(h));
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const float* v = image.data() + (static_cast<std::size_t>(y * w + x)) * c;
      const bool chart = std::all_of(v, v + c, [](float q) { return std::isfinite(q); });
      Eigen::Vector3f linear = colours.no_chart;
      if (chart) {
        linear = colours.background;
        for (std::size_t k = 0; k < c; ++k) {
          const float q = std::clamp(v[k], 0.0f, 1.0f);
          linear += std::pow(q, kGamma) * (colours.dye[k] - colours.background);
        }
        linear = linear.cwiseMax(0.0f).cwiseMin(1.0f);
      }
      t.set(static_cast<int>(x), static_cast<int>(h - 1 - y), render::opaque_srgb8(linear));
    }
  return t;
}

}  // namespace rectatlas::cli
