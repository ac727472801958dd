#pragma once
//! \file image_io.h
//! \brief Writers of the atlas's image outputs: geometry images as OpenEXR (tinyexr) and the
//! textured output mesh as glTF 2.0 binary (tinygltf).
//!
//! Every writer goes through a temporary file renamed over the target, so a failed write never
//! leaves a partial file or touches an existing one.

#include <rectatlas/atlas.h>
#include <rectatlas/chart.h>
#include <rectatlas/geometry_image.h>
#include <rectatlas/render.h>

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
//! row H − 1 − y so that the atlas origin is the lower left corner of the picture (DESIGN.md).
//! \throws UsageError when the geometry image is empty or larger than 2³¹ − 1 pixels a side.
FloatImage geometry_float_image(const atlas::GeometryImage& image, GeometryChannel channel);

//! write_exr() of geometry_float_image(): the files `positions.exr` and `normals.exr` of the
//! output contract.
void write_geometry_exr(const std::string& path, const atlas::GeometryImage& image,
                        GeometryChannel channel);

struct GlbOptions {
  std::string generator = "rectatlas";  //!< asset.generator
};

//! Writes the output mesh as glTF 2.0 binary (.glb): one node, one mesh, one triangle primitive
//! with POSITION (with min/max), NORMAL (mesh::vertex_normals), TEXCOORD_0 and uint32 indices,
//! and one material whose baseColorTexture is `texture` embedded as PNG in the binary buffer
//! (sampler: linear, no mipmaps, clamp to edge; double-sided, metallic 0, roughness 1).
//! As in mesh.obj there is one vertex per mesh vertex and distinct atlas UV (a border vertex
//! appears once per chart it belongs to, twice on a seam of one chart), faces grouped by chart.
//! glTF's texture origin is the TOP left: TEXCOORD_0 = (u, 1 − v) of the atlas UV (u, v)
//! (atlas::atlas_uv), which matches `texture` stored row 0 at the top. Positions, normals and
//! UVs are 32-bit floats.
//! The atlas must be a single texture of the texture's size (side_by_side() lays out a
//! per-chart packing in one; the GLB's UVs then follow that layout, not mesh.obj's).
//! \throws UsageError when the chart set and atlas disagree, the atlas has several textures,
//! the texture is empty or not W × H, or the mesh exceeds 2³² − 1 vertices; Error when
//! encoding or writing fails.
void write_glb(const std::string& path, const chart::ChartSet& charts, const atlas::Atlas& atlas,
               const render::Image& texture, const GlbOptions& options = {});

}  // namespace rectatlas::io
