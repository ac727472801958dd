#pragma once
//! \file exr.h
//! \brief The geometry images as OpenEXR (tinyexr).
//!
//! Every writer goes through a temporary file renamed over the target, so a failed write never
//! leaves a partial file or touches an existing one.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/render/render.h>

#include <string>
#include <vector>

namespace rectatlas::io {

//! A 32-bit float RGBA image, row-major, 4 floats per pixel, row 0 at the TOP (as OpenEXR and
//! PNG store images).
struct FloatImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  //!< width * height * 4 floats
};

//! Writes a scanline OpenEXR file with channels R, G, B, A as 32-bit floats, ZIP-compressed
//! (lossless: reading it back gives the same bits). \throws UsageError when the image is empty
//! or its rgba size does not match; Error when encoding or writing fails.
void write_exr(const std::string& path, const FloatImage& image);

enum class GeometryChannel { kPositions, kNormals };

//! One channel of a geometry image as a float image: RGB = the position (or unit normal) as
//! 32-bit floats, A = the coverage mask (1 at chart samples, 0 elsewhere), atlas row y at image
//! row H − 1 − y so that the atlas origin is the lower left corner of the picture
//! (docs/architecture.md, "Texel convention").
//! \throws UsageError when the geometry image is empty or larger than 2³¹ − 1 pixels a side.
FloatImage geometry_float_image(const atlas::GeometryImage& image, GeometryChannel channel);

//! write_exr() of geometry_float_image(): the files `positions.exr` and `normals.exr` of the
//! output contract.
void write_geometry_exr(const std::string& path, const atlas::GeometryImage& image,
                        GeometryChannel channel);

}  // namespace rectatlas::io
