#pragma once
//! \file render.h
//! \brief A small, deterministic software rasterizer for pictures of meshes (charts, previews).
//!
//! Orthographic camera framing the mesh's bounding sphere, z-buffer, headlight Lambert lighting
//! (two-sided, flat or smooth), optional supersampling and face outlines. A view is drawn by one
//! thread (render_views() draws several at once) free of floating-point races: the same mesh,
//! shader, view and options give byte-identical images. Colours passed in and out of shaders are
//! linear RGB in [0, 1]; images hold 8-bit sRGB.

#include <rectatlas/mesh/handle.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace rectatlas::render {

//! An 8-bit sRGB image with straight (non-premultiplied) alpha, 4 bytes per pixel, row-major,
//! row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  //!< width * height * 4 bytes: R, G, B, A of each pixel

  Image() = default;
  //! A width × height image filled with one colour. \pre width, height ≥ 0.
  Image(int w, int h, std::array<std::uint8_t, 4> fill = {0, 0, 0, 255});

  bool empty() const { return width <= 0 || height <= 0; }
  //! The 4 bytes of pixel (x, y), x to the right, y down from the top. \pre inside the image.
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(x));
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(x));
  }
  //! Pixel (x, y) as {R, G, B, A}. \pre inside the image.
  std::array<std::uint8_t, 4> at(int x, int y) const {
    const std::uint8_t* p = pixel(x, y);
    return {p[0], p[1], p[2], p[3]};
  }
  void set(int x, int y, std::array<std::uint8_t, 4> value) {
    std::uint8_t* p = pixel(x, y);
    for (int c = 0; c < 4; ++c) p[c] = value[static_cast<std::size_t>(c)];
  }
};

//! An orthographic viewpoint. The camera sits outside the mesh's bounding sphere and looks along
//! `direction` (from the camera towards the mesh); `up` is the world direction that appears
//! upwards in the picture (it need not be orthogonal to `direction`; when parallel to it, a
//! perpendicular one is chosen). Looking along (0, 0, -1) with up (0, 1, 0) shows +x to the right
//! and +y up.
struct View {
  Eigen::Vector3d direction = Eigen::Vector3d(0.0, 0.0, -1.0);  //!< need not be unit, not zero
  Eigen::Vector3d up = Eigen::Vector3d(0.0, 1.0, 0.0);          //!< need not be unit
};

//! `count` views around the y axis, 30° above the horizon, the first from the front-right
//! three-quarter position (camera at +x +y +z looking at the centre), then stepping 360°/count
//! in azimuth: count = 2 gives front 3/4 and back 3/4. Deterministic.
//! \throws UsageError when count < 0 (0 gives no views).
std::vector<View> default_views(int count = 2);

struct RenderOptions {
  int width = 640;      //!< image width in pixels, 1 .. 16384
  int height = 640;     //!< image height in pixels, 1 .. 16384
  int supersample = 2;  //!< samples per pixel along each axis (1 = no antialiasing), 1 .. 8
  std::array<std::uint8_t, 3> background{255, 255, 255};  //!< sRGB colour where no face is seen
  double margin = 0.05;  //!< border around the bounding sphere, fraction of its radius (0: none)
  bool smooth_shading = true;  //!< interpolate vertex normals; false: one normal per face
  double ambient = 0.25;  //!< unlit brightness as a fraction of the albedo, 0 .. 1 (1 = unshaded)
  bool outline_faces = false;     //!< darken a thin band along every face edge
  double outline_width = 1.0;     //!< total width of a face outline in pixels (when outline_faces)
  double outline_darkness = 0.5;  //!< fraction of the colour an outline removes, 0 .. 1
};

//! The albedo at a point of a face: linear RGB, nominally in [0, 1] (clamped after lighting).
//! `barycentric` holds the weights of mesh.vertices(face) in that order, each in [0, 1],
//! summing to 1. Called once per face seen in a pixel (at the centroid of the samples it covers
//! there), in a fixed order, from the calling thread (render_views(): from the thread drawing that
//! view, several views at once).
using Shader = std::function<Eigen::Vector3f(Face face, const Eigen::Vector3d& barycentric)>;

//! Renders the mesh from `view`: orthographic projection framing the bounding sphere of the
//! mesh's face vertices (centred, the sphere plus `margin` touching the shorter image side),
//! z-buffered (on equal depth the lower face index wins), lit by a headlight (light along the
//! view direction) with Lambert shading, two-sided so back faces of open meshes are lit too.
//! A mesh with no faces gives a background-only image. Alpha is 255 everywhere.
//! Cost: O(#faces + width · height · supersample²) with about one shader call per pixel, memory
//! 8 bytes per sample.
//! \throws UsageError when an option is out of range, the view direction is zero or not finite,
//! the shader is empty, or a face has a vertex with a non-finite position.
Image render(const Mesh& mesh, const Shader& shader, const View& view,
             const RenderOptions& options = {});

//! render() from each of `views`, in parallel in the caller's task arena: the same images, with
//! the mesh framed once for all of them (its face vertices, their bounding sphere, the normals).
//! \throws UsageError as render(), before any view is drawn.
std::vector<Image> render_views(const Mesh& mesh, const Shader& shader, std::span<const View> views,
                                const RenderOptions& options = {});

//! render() with one constant linear-RGB colour per face (e.g. from distinct_colors()).
//! \throws UsageError when face_colors.size() != mesh.num_faces(), or as render().
Image render_face_colors(const Mesh& mesh, std::span<const Eigen::Vector3f> face_colors,
                         const View& view, const RenderOptions& options = {});

//! The images side by side, left to right. The result is as tall as the tallest; shorter images
//! are centred vertically on `pad`. An empty span gives an empty image.
Image hconcat(std::span<const Image> images,
              std::array<std::uint8_t, 4> pad = {255, 255, 255, 255});

//! n well-separated colours as linear RGB: golden-ratio hue steps, each colour taking the value
//! and saturation (of 3 × 3 levels) that keeps it farthest from the 128 colours before it: 50
//! colours are > 50/255 apart in sRGB, 100 > 25/255. Deterministic; colour i does not depend on
//! n. O(n), about 2 µs per colour.
std::vector<Eigen::Vector3f> distinct_colors(std::size_t n);

//! sRGB encoding of a linear value in [0, 1] (clamped) to 8 bits, and its inverse.
std::uint8_t linear_to_srgb8(float linear);
//! An opaque RGBA8 pixel from a linear RGB colour (each channel through linear_to_srgb8).
std::array<std::uint8_t, 4> opaque_srgb8(const Eigen::Vector3f& linear);
float srgb8_to_linear(std::uint8_t srgb);

//! Writes the image as an 8-bit RGBA PNG, atomically (a temporary file renamed over `path`).
//! \throws UsageError when the image is empty or its rgba size does not match;
//! Error when encoding or writing fails.
void write_png(const std::string& path, const Image& image);

//! The image encoded as an 8-bit RGBA PNG in memory (to embed it, e.g. in a glTF binary).
//! \throws UsageError as write_png; Error when encoding fails.
std::vector<std::uint8_t> encode_png(const Image& image);

}  // namespace rectatlas::render
