#pragma once
// The fluid command's dye as a texture over the atlas, to render frames of it on the mesh
// (atlas::preview_picture) and write them as one animation (writers/webp.h).

#include <rectatlas/render/render.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace rectatlas::cli {

//! Colours of dye_texture(), linear RGB in [0, 1].
struct DyeColours {
  //! Dye k at full concentration: orange, cyan, magenta (orange and cyan, nearly complementary,
  //! add up to a near-white; orange and magenta to a red, cyan and magenta to a lavender).
  std::array<Eigen::Vector3f, 3> dye = {Eigen::Vector3f(1.0f, 0.35f, 0.02f),
                                        Eigen::Vector3f(0.02f, 0.6f, 1.0f),
                                        Eigen::Vector3f(0.85f, 0.03f, 0.6f)};
  //! A chart texel free of dye: near-black (sRGB 33, 33, 39), light enough that the shading
  //! shows the shape where no dye is.
  Eigen::Vector3f background{0.015f, 0.015f, 0.02f};
  Eigen::Vector3f no_chart{0.2f, 0.2f, 0.2f};  //!< mid grey (sRGB 124), as the pattern textures
};

//! Up to three dyes over a W × H atlas image as an opaque sRGB texture, row 0 at the top
//! (atlas row y at texture row H − 1 − y), ready for atlas::preview_picture().
//! `image` holds `channels` floats per pixel, interleaved: pixel (x, y) at (y·W + x)·channels,
//! y = 0 the bottom row, as pde::to_atlas_image() gives it. A pixel with any non-finite value is
//! no chart (NaN where to_atlas_image() has no sample) and shows `no_chart`. Elsewhere each
//! concentration is clamped to q ∈ [0, 1] and the dyes add as light over the background:
//!   linear = background + Σ_k q_k^2.2 · (dye_k − background), each channel clamped to [0, 1],
//! so that one dye's sRGB value, and with it roughly its perceived lightness, rises evenly
//! with q (sRGB ≈ q · dye_k in sRGB), and overlapping dyes mix towards white.
//! \throws UsageError when channels is not 1, 2 or 3, W or H is not in 1 .. 16384, or the
//! image does not hold W · H · channels floats.
render::Image dye_texture(const std::vector<float>& image, int channels, std::int64_t w,
                          std::int64_t h, const DyeColours& colours = {});

}  // namespace rectatlas::cli
