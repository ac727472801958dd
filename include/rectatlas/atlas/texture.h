#pragma once
//! \file atlas_texture.h
//! \brief A baked atlas texture: a 3D solid checker evaluated at every chart sample's surface
//! position, and bilinear lookups in it at atlas UVs.
//!
//! The colour of a sample depends only on its surface point (and, inside a chart, on the chart's
//! tint), and border samples are the same surface points with bit-identical positions in every
//! chart that holds them (geometry_image.h), so a bilinear lookup at the atlas UVs of a point on a
//! border gives the same colour from either chart: the texture is seamless.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/render/render.h>

#include <Eigen/Core>

#include <cstdint>

namespace rectatlas::atlas {

//! The largest atlas side a baked texture (and so --glb) takes: 16384 pixels, about 1 GB of RGBA.
inline constexpr std::int64_t kMaxTextureSide = 16384;

struct TextureOptions {
  //! Edge of a checker cell, in texels: cells are cubes of checker_texels / γ units of 3D length,
  //! so a cell spans about that many texels where the stretch is 1. > 0.
  double checker_texels = 16.0;
  //! How strongly a chart's colour (render::distinct_colors) tints its interior samples, 0 .. 1
  //! (0: plain grey checker). Border samples, shared by several charts, stay untinted so that
  //! they agree in every chart: each chart's tint fades out over its outermost texel.
  double tint = 0.35;
  //! Brightness of the dark cells relative to the light ones, 0 .. 1.
  double dark = 0.25;
  //! Rounds of dilation: each grows every chart by one texel into unused pixels (averaging the
  //! filled neighbours), so filtered lookups at a block's edge never blend in the background.
  //! 0: none. Unused pixels left over are white with alpha 0.
  int dilate = 2;
};

//! The checker texture of an atlas as an RGBA8 sRGB image of W × H pixels, row 0 at the TOP:
//! atlas pixel (x, y) is image pixel (x, H − 1 − y), so atlas UV (u, v) is image UV
//! (u, 1 − v) as glTF and PNG viewers expect. Chart samples have alpha 255.
//! Light cells are those whose integer cell coordinates sum to an even number; the transition
//! between cells is a ramp one texel (1/γ) wide, so the checker is antialiased at the texture's
//! resolution. The cell lattice is aligned with the axes, offset a quarter cell from the
//! bounding box's centre so that a symmetric mesh's planes of symmetry do not run along cell
//! faces.
//! \pre a single-texture atlas (side_by_side() lays out a per-chart packing in one).
//! \throws UsageError when options are out of range, the atlas has several textures or is
//! larger than 16384 pixels a side, γ is not positive, or `geometry` does not have its size.
render::Image bake_checker_texture(const chart::ChartSet& charts, const Atlas& atlas,
                                   const GeometryImage& geometry,
                                   const TextureOptions& options = {});

//! Bilinear lookup at atlas UV `uv` (origin lower left, texel centres at ((x + 0.5) / W,
//! (y + 0.5) / H), as docs/architecture.md) in a texture baked as above, clamped at the edges.
//! Texels are decoded from sRGB before they are blended, as a GPU does with an sRGB texture; the
//! result is linear RGB (black for an empty texture).
Eigen::Vector3f sample_bilinear(const render::Image& texture, const Eigen::Vector2d& uv);

}  // namespace rectatlas::atlas
