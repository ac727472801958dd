#pragma once
//! \file glb.h
//! \brief The textured output mesh as glTF 2.0 binary (tinygltf), through a temporary file
//! renamed over the target.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/render/render.h>

#include <string>

namespace rectatlas::io {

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
