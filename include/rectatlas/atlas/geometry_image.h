#pragma once
//! \file geometry_image.h
//! \brief Geometry images (Carr et al. 2006, §1 and §6; Gu et al. 2002): the surface sampled at
//! every chart sample of the atlas, positions and unit normals per pixel.
//!
//! Chart k's sample (i, j), 0 ≤ i ≤ w, 0 ≤ j ≤ h, is atlas pixel atlas_position(placement,
//! rectangle, (i, j)) (docs/architecture.md, "Texel convention"). Samples strictly inside a
//! rectangle are interpolated barycentrically in the face whose UV triangle holds them. Samples on
//! a rectangle's sides are border samples: by invariant 3 the same surface point appears in every
//! chart that shares the segment, so each is computed once from its segment (walking the segment as
//! stored, interpolating along the edge that holds the texel offset) and copied bit for bit into
//! every chart (both sides of a seam included). Fixed and corner vertices get exactly their
//! vertex's position and normal. Hence a geometry image has no cracks: neighbouring charts hold
//! identical values along their common borders.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rectatlas::atlas {

struct GeometryImageOptions {
  //! Worker threads (0: all cores). The result never depends on it.
  int threads = 0;
  //! Sample the normals too; false leaves GeometryImage::normals empty (a checker bake reads
  //! only the positions, and skips a second W × H image of doubles).
  bool normals = true;
  //! Keep where each sample lies on the mesh (GeometryImage::locations): what per-vertex
  //! fields are sampled through and what the image-space PDE layer reads back at vertices.
  bool locations = false;
};

//! A point of the chart set's mesh: barycentric weights of vertices(face)[0..2], summing to 1,
//! none negative.
struct SurfacePoint {
  Index face = kInvalidIndex;
  std::array<double, 3> weights{0.0, 0.0, 0.0};
};

//! W × H images over the atlas, pixel (x, y) at index y · W + x with y = 0 the BOTTOM row
//! (the atlas's own orientation; image writers flip it where their format starts at the top).
struct GeometryImage {
  std::int64_t width = 0;   //!< W, as the atlas
  std::int64_t height = 0;  //!< H, as the atlas
  //! Surface position per pixel; zero where mask is 0.
  std::vector<Eigen::Vector3d> positions;
  //! Unit normal per pixel, interpolated from area-and-angle weighted vertex normals
  //! (mesh::vertex_normals) and normalized; zero where mask is 0 (and where the interpolated
  //! normal vanishes, which only opposite vertex normals across a fold can cause). Empty when
  //! GeometryImageOptions::normals is false.
  std::vector<Eigen::Vector3d> normals;
  //! 1 at chart samples, 0 at unused pixels.
  std::vector<std::uint8_t> mask;
  //! Where each pixel's sample lies on the mesh, interpolated exactly as its position is (a
  //! border sample on the edge or vertex that holds it, in one of the faces there); face
  //! kInvalidIndex where mask is 0. Empty unless GeometryImageOptions::locations.
  std::vector<SurfacePoint> locations;
  std::size_t samples = 0;  //!< pixels with mask 1
  //! Border samples computed: texels + 1 per segment (a segment end shared by several
  //! segments counts once for each).
  std::size_t border_samples = 0;
  //! Interior samples farther than 10⁻⁶ × the rectangle's longer side (in texels) outside the
  //! UV triangle that holds them best (largest smallest barycentric weight), i.e. in a round-off
  //! gap of the embedding, taken from the nearest face instead.
  std::size_t nearest_face_fallbacks = 0;
  double seconds = 0.0;

  std::size_t index(std::int64_t x, std::int64_t y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
};

//! Samples the surface at every chart sample of the atlas.
//! \pre the chart set satisfies invariants 1–3 (chart::check_chart_set) and the atlas
//! invariant 4 (check_atlas).
//! Cost: O(W · H + #faces), about 50 bytes per atlas pixel.
//! The atlas must be a single texture: lay out a per-chart packing (PackOptions::per_chart)
//! with side_by_side() first.
//! \throws UsageError when the atlas has several textures, does not place every chart, its
//! size is not positive or a block leaves it, or threads < 0; MethodError when a chart's border
//! does not lie where its loop's texel offsets put it (an invariant broken upstream), naming the
//! chart and segment.
GeometryImage sample_geometry(const chart::ChartSet& charts, const Atlas& atlas,
                              const GeometryImageOptions& options = {});

}  // namespace rectatlas::atlas
