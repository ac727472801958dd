#pragma once
//! \file atlas_pictures.h
//! \brief Pictures of an atlas: the chart layout, the stretch over it, and the mesh rendered with
//! a checker texture through it.

#include <rectatlas/atlas.h>
#include <rectatlas/render.h>

namespace rectatlas::atlas {

struct PictureOptions {
  //! The atlas pictures are drawn at the atlas's size, scaled down so neither side exceeds this.
  int max_side = 2048;
  //! Checker cells of the preview, in texels.
  int checker_texels = 8;
  //! Views of the preview, side by side (render::default_views).
  int views = 2;
  int view_size = 640;  //!< pixels per preview view
};

//! The atlas with each chart's faces in its colour (render::distinct_colors), its sample block
//! in a lighter tint and its rectangle's outline dark; unused pixels white.
render::Image layout_picture(const chart::ChartSet& charts, const Atlas& atlas,
                             const PictureOptions& options = {});

//! Per-face sampling over the atlas, as in Fig. 7 of the paper: the ratio of surface area to UV
//! area (UV scaled to the surface's total area), white at 1, towards red where a texel covers
//! more surface than average (under-sampled), towards blue where it covers less, saturating at
//! a factor 4.
render::Image stretch_picture(const chart::ChartSet& charts, const Atlas& atlas,
                              const PictureOptions& options = {});

//! The mesh rendered with a checker of checker_texels-texel cells through each chart's texels,
//! tinted by chart, from `views` viewpoints.
render::Image preview_picture(const chart::ChartSet& charts, const Atlas& atlas,
                              const PictureOptions& options = {});

}  // namespace rectatlas::atlas
