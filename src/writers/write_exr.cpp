// OpenEXR output through tinyexr: float RGBA, and geometry images flipped to top-first rows.

#include <rectatlas/mesh/error.h>
#include <rectatlas/writers/exr.h>

#include <fmt/format.h>

#include <tinyexr.h>

#include <array>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <rectatlas/io/atomic_file.h>

namespace rectatlas::io {

namespace {

// The file's channel planes, in its channel order: A, B, G, R (EXR sorts channel names, and
// readers expect them sorted), each width × height floats, top row first.
using Planes = std::array<std::vector<float>, 4>;

void write_planes(const std::string& path, int width, int height, Planes& planes) {
  constexpr std::array<const char*, 4> kName = {"A", "B", "G", "R"};
  std::array<unsigned char*, 4> plane_ptr{};
  for (std::size_t c = 0; c < 4; ++c)
    plane_ptr[c] = reinterpret_cast<unsigned char*>(planes[c].data());
  EXRImage exr;
  InitEXRImage(&exr);
  exr.images = plane_ptr.data();
  exr.width = width;
  exr.height = height;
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

// The values a geometry image holds for `channel`, once its sizes are checked.
const std::vector<Eigen::Vector3d>& checked_values(const atlas::GeometryImage& g,
                                                   GeometryChannel channel) {
  if (g.width <= 0 || g.height <= 0 || g.width > INT_MAX || g.height > INT_MAX)
    throw UsageError(
        fmt::format("geometry image: {}x{} cannot be written as an image", g.width, g.height));
  const std::size_t pixels = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  const std::vector<Eigen::Vector3d>& values =
      channel == GeometryChannel::kPositions ? g.positions : g.normals;
  if (channel == GeometryChannel::kNormals && g.normals.empty())
    throw UsageError("geometry image: it holds no normals (sampled with normals = false)");
  if (values.size() != pixels || g.mask.size() != pixels)
    throw UsageError(fmt::format("geometry image: {}x{} pixels but {} values and {} mask entries",
                                 g.width, g.height, values.size(), g.mask.size()));
  return values;
}

}  // namespace

void write_exr(const std::string& path, const FloatImage& image) {
  if (image.width <= 0 || image.height <= 0)
    throw UsageError(
        fmt::format("{}: cannot write an empty {}x{} image", path, image.width, image.height));
  const std::size_t pixels =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (image.rgba.size() != 4 * pixels)
    throw UsageError(fmt::format("{}: image holds {} floats, {}x{} RGBA needs {}", path,
                                 image.rgba.size(), image.width, image.height, 4 * pixels));
  constexpr std::array<std::size_t, 4> kSource = {3, 2, 1, 0};  // A, B, G, R from RGBA
  Planes planes;
  for (std::size_t c = 0; c < 4; ++c) {
    planes[c].resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i) planes[c][i] = image.rgba[4 * i + kSource[c]];
  }
  write_planes(path, image.width, image.height, planes);
}

FloatImage geometry_float_image(const atlas::GeometryImage& g, GeometryChannel channel) {
  const std::vector<Eigen::Vector3d>& values = checked_values(g, channel);
  FloatImage out;
  out.width = static_cast<int>(g.width);
  out.height = static_cast<int>(g.height);
  out.rgba.resize(4 * static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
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
  // Straight into the planes, not through geometry_float_image(): at 16384² an interleaved copy
  // and its planes would take 4 GiB of temporaries each.
  const std::vector<Eigen::Vector3d>& values = checked_values(image, channel);
  const std::size_t pixels =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  Planes planes;
  for (auto& plane : planes) plane.resize(pixels);
  for (std::int64_t y = 0; y < image.height; ++y)
    for (std::int64_t x = 0; x < image.width; ++x) {
      const std::size_t from = image.index(x, y), to = image.index(x, image.height - 1 - y);
      planes[0][to] = image.mask[from] != 0 ? 1.0F : 0.0F;
      for (std::size_t c = 0; c < 3; ++c)
        planes[3 - c][to] = static_cast<float>(values[from][static_cast<Eigen::Index>(c)]);
    }
  write_planes(path, static_cast<int>(image.width), static_cast<int>(image.height), planes);
}

}  // namespace rectatlas::io
