#pragma once
//! \file atlas_pictures.h
//! \brief Pictures of an atlas: the chart layout, the stretch over it, and the mesh rendered with
//! a checker texture through it.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/render/render.h>

#include <functional>

namespace rectatlas::atlas {

struct PictureOptions {
  //! The atlas pictures are drawn at the atlas's size, scaled down so neither side exceeds this.
  int max_side = 2048;
  //! Checker cells of the preview's baked texture (atlas_texture.h), in texels: 3D cubes of
  //! checker_texels / γ units of length.
  int checker_texels = 16;
  //! Views of the preview, side by side (render::default_views).
  int views = 2;
  int view_size = 640;  //!< pixels per preview view
  //! The preview bakes its texture (and samples the geometry for it, about 50 bytes a pixel)
  //! only for atlases of at most this many pixels (and kMaxTextureSide a side); larger ones are
  //! previewed with a checker of
  //! checker_texels-texel cells in each chart's own texel grid, which shows the layout but not
  //! the seams.
  double max_baked_pixels = 4096.0 * 4096.0;
};

//! The atlas with each chart's faces in its colour (render::distinct_colors), its sample block
//! in a lighter tint and its rectangle's outline dark; unused pixels white.
render::Image layout_picture(const chart::ChartSet& charts, const Atlas& atlas,
                             const PictureOptions& options = {});

//! Per-face sampling over the atlas, as in Fig. 7 of the paper: the ratio of surface area to UV
//! area (UV scaled to the surface's total area), white at 1, towards blue where a texel covers
//! more surface than average (under-sampled), towards red where it covers less (over-sampled,
//! the colours of the paper's Fig. 7), saturating at
//! a factor 4.
render::Image stretch_picture(const chart::ChartSet& charts, const Atlas& atlas,
                              const PictureOptions& options = {});

//! The mesh rendered through the atlas from `views` viewpoints (render::default_views): every
//! fragment looks up the baked checker texture (bake_checker_texture with checker_texels)
//! bilinearly at its interpolated atlas UV, so a wrong UV or a seam shows as a broken checker.
//! One texture per chart (PackOptions::per_chart) is baked over side_by_side(atlas). Beyond
//! max_baked_pixels the checker is drawn in texel space instead (PictureOptions).
//! \throws UsageError when checker_texels < 1, or as bake_checker_texture and render::render.
render::Image preview_picture(const chart::ChartSet& charts, const Atlas& atlas,
                              const PictureOptions& options = {});

//! preview_picture() with a texture already baked over the atlas (row 0 at the top, as
//! bake_checker_texture makes it) of a single-texture atlas. \throws UsageError when the atlas
//! has several textures or the texture is not W × H.
render::Image preview_picture(const chart::ChartSet& charts, const Atlas& atlas,
                              const render::Image& texture, const PictureOptions& options = {});

//! The mesh rendered through the atlas from `views` viewpoints, each fragment the linear RGB
//! colour `colour` gives at its interpolated atlas UV (atlas_uv()'s, in [0, 1]²): a field
//! drawn per fragment instead of baked into a texture, so that lines on it (isolines) are as
//! sharp as the picture and not one texel wide. \throws UsageError when the atlas has several
//! textures or is not of these charts.
render::Image atlas_field_picture(
    const chart::ChartSet& charts, const Atlas& atlas,
    const std::function<Eigen::Vector3f(const Eigen::Vector2d&)>& colour,
    const PictureOptions& options = {});

}  // namespace rectatlas::atlas
