// OpenEXR output through tinyexr: float RGBA, and geometry images flipped to top-first rows.

#include <rectatlas/error.h>
#include <rectatlas/image_io.h>

#include <fmt/format.h>

#include <tinyexr.h>

#include <array>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "io/file.h"

namespace rectatlas::io {

void write_exr(const std::string& path, const FloatImage& image) {
  if (image.width <= 0 || image.height <= 0)
    throw UsageError(
        fmt::format("{}: cannot write an empty {}x{} image", path, image.width, image.height));
  const std::size_t pixels =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (image.rgba.size() != 4 * pixels)
    throw UsageError(fmt::format("{}: image holds {} floats, {}x{} RGBA needs {}", path,
                                 image.rgba.size(), image.width, image.height, 4 * pixels));
  // tinyexr takes one plane per channel, in the file's channel order: A, B, G, R (EXR sorts
  // channel names, and readers expect them sorted).
  constexpr std::array<int, 4> kSource = {3, 2, 1, 0};
  constexpr std::array<const char*, 4> kName = {"A", "B", "G", "R"};
  std::array<std::vector<float>, 4> planes;
  std::array<unsigned char*, 4> plane_ptr{};
  for (std::size_t c = 0; c < 4; ++c) {
    planes[c].resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i)
      planes[c][i] = image.rgba[4 * i + static_cast<std::size_t>(kSource[c])];
    plane_ptr[c] = reinterpret_cast<unsigned char*>(planes[c].data());
  }
  EXRImage exr;
  InitEXRImage(&exr);
  exr.images = plane_ptr.data();
  exr.width = image.width;
  exr.height = image.height;
  exr.num_channels = 4;

  EXRHeader header;
  InitEXRHeader(&header);
  std::array<EXRChannelInfo, 4> channels{};
  std::array<int, 4> pixel_types{}, requested{};
  for (std::size_t c = 0; c < 4; ++c) {
    std::strncpy(channels[c].name, kName[c], sizeof channels[c].name - 1);
    pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
    requested[c] = TINYEXR_PIXELTYPE_FLOAT;
  }
  header.num_channels = 4;
  header.channels = channels.data();
  header.pixel_types = pixel_types.data();
  header.requested_pixel_types = requested.data();
  header.compression_type = TINYEXR_COMPRESSIONTYPE_ZIP;

  unsigned char* memory = nullptr;
  const char* err = nullptr;
  const std::size_t size = SaveEXRImageToMemory(&exr, &header, &memory, &err);
  const std::unique_ptr<unsigned char, decltype(&std::free)> owned(memory, &std::free);
  if (size == 0 || memory == nullptr) {
    const std::string reason = err != nullptr ? err : "unknown error";
    if (err != nullptr) FreeEXRErrorMessage(err);
    throw Error(fmt::format("{}: OpenEXR encoding failed: {}", path, reason));
  }
  AtomicFile file(path);
  file.write(memory, size);
  file.commit();
}

FloatImage geometry_float_image(const atlas::GeometryImage& g, GeometryChannel channel) {
  if (g.width <= 0 || g.height <= 0 || g.width > INT_MAX || g.height > INT_MAX)
    throw UsageError(
        fmt::format("geometry image: {}x{} cannot be written as an image", g.width, g.height));
  const std::size_t pixels = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  const std::vector<Eigen::Vector3d>& values =
      channel == GeometryChannel::kPositions ? g.positions : g.normals;
  if (values.size() != pixels || g.mask.size() != pixels)
    throw UsageError(fmt::format("geometry image: {}x{} pixels but {} values and {} mask entries",
                                 g.width, g.height, values.size(), g.mask.size()));
  FloatImage out;
  out.width = static_cast<int>(g.width);
  out.height = static_cast<int>(g.height);
  out.rgba.resize(4 * pixels);
  for (std::int64_t y = 0; y < g.height; ++y)
    for (std::int64_t x = 0; x < g.width; ++x) {
      const std::size_t from = g.index(x, y);
      float* p = out.rgba.data() + 4 * g.index(x, g.height - 1 - y);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<float>(values[from][c]);
      p[3] = g.mask[from] != 0 ? 1.0F : 0.0F;
    }
  return out;
}

void write_geometry_exr(const std::string& path, const atlas::GeometryImage& image,
                        GeometryChannel channel) {
  write_exr(path, geometry_float_image(image, channel));
}

}  // namespace rectatlas::io
