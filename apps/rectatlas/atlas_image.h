#pragma once
// The float images the pde commands write (pattern.exr, distance.exr) from atlas images.

#include <rectatlas/writers/exr.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rectatlas::cli {

//! Up to three channels of a W × H atlas image (pixel (x, y) at y·W + x, y = 0 the bottom row,
//! as pde::to_atlas_image() gives it, not finite in the first channel where no chart is) as R,
//! G, B of a float image, row 0 at the top; A is 1 on the charts, 0 elsewhere. A null channel
//! stays 0.
template <class T>
io::FloatImage float_atlas_image(std::int64_t w, std::int64_t h,
                                 const std::array<const std::vector<T>*, 3>& rgb) {
  io::FloatImage f;
  f.width = static_cast<int>(w);
  f.height = static_cast<int>(h);
  f.rgba.assign(static_cast<std::size_t>(4 * w * h), 0.0F);
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const auto at = static_cast<std::size_t>(y * w + x);
      if (!std::isfinite((*rgb[0])[at])) continue;
      float* px = &f.rgba[static_cast<std::size_t>(4 * ((h - 1 - y) * w + x))];
      for (std::size_t c = 0; c < 3; ++c)
        if (rgb[c] != nullptr) px[c] = static_cast<float>((*rgb[c])[at]);
      px[3] = 1.0F;
    }
  return f;
}

}  // namespace rectatlas::cli
