// Images: construction, side-by-side layout, colour helpers, PNG output, default views.

#include <rectatlas/mesh/error.h>
#include <rectatlas/render/render.h>

#include <rectatlas/io/atomic_file.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>

#include <png.h>

namespace rectatlas::render {
namespace {

constexpr int kEncodeSteps = 1 << 14;  // resolution of the linear → sRGB table

float srgb_to_linear(float c) {
  return c <= 0.04045F ? c / 12.92F : std::pow((c + 0.055F) / 1.055F, 2.4F);
}

const std::array<std::uint8_t, kEncodeSteps + 1>& encode_table() {
  static const auto table = [] {
    std::array<std::uint8_t, kEncodeSteps + 1> t{};
    for (int i = 0; i <= kEncodeSteps; ++i) {
      const double l = static_cast<double>(i) / kEncodeSteps;
      const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
      t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(255.0 * s));
    }
    return t;
  }();
  return table;
}

const std::array<float, 256>& decode_table() {
  static const auto table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i)
      t[static_cast<std::size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0F);
    return t;
  }();
  return table;
}

// HSV (all in [0, 1]) to sRGB-encoded RGB in [0, 1]: channel n of (5, 3, 1) is
// v - v s clamp(min(k, 4 - k), 0, 1) with k = (n + 6 h) mod 6.
Eigen::Vector3f hsv_to_rgb(double h, double s, double v) {
  auto channel = [&](double n) {
    const double k = std::fmod(n + 6.0 * (h - std::floor(h)), 6.0);
    return static_cast<float>(v - v * s * std::clamp(std::min(k, 4.0 - k), 0.0, 1.0));
  };
  return {channel(5.0), channel(3.0), channel(1.0)};
}

}  // namespace

Image::Image(int w, int h, std::array<std::uint8_t, 4> fill)
    : width(std::max(0, w)), height(std::max(0, h)) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  rgba.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i) std::memcpy(rgba.data() + 4 * i, fill.data(), 4);
}

std::uint8_t linear_to_srgb8(float linear) {
  if (!(linear > 0.0F)) return 0;  // also NaN
  if (linear >= 1.0F) return 255;
  // Positive here, so adding one half and truncating rounds to nearest (without a libm call).
  const float scaled = linear * static_cast<float>(kEncodeSteps) + 0.5F;
  const auto i = static_cast<std::size_t>(scaled);
  return encode_table()[i];
}

std::array<std::uint8_t, 4> opaque_srgb8(const Eigen::Vector3f& linear) {
  return {linear_to_srgb8(linear.x()), linear_to_srgb8(linear.y()), linear_to_srgb8(linear.z()),
          255};
}

float srgb8_to_linear(std::uint8_t srgb) { return decode_table()[srgb]; }

std::vector<View> default_views(int count) {
  if (count < 0) throw UsageError(fmt::format("default_views: count {} is negative", count));
  constexpr double kElevation = 30.0 * std::numbers::pi / 180.0;
  std::vector<View> views;
  views.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double azimuth = std::numbers::pi / 4.0 + 2.0 * std::numbers::pi * i / count;
    // Camera position on the unit sphere: azimuth from +z towards +x, elevation above y = 0.
    const Eigen::Vector3d eye(std::sin(azimuth) * std::cos(kElevation), std::sin(kElevation),
                              std::cos(azimuth) * std::cos(kElevation));
    views.push_back(View{-eye, Eigen::Vector3d(0.0, 1.0, 0.0)});
  }
  return views;
}

Image hconcat(std::span<const Image> images, std::array<std::uint8_t, 4> pad) {
  int width = 0, height = 0;
  for (const Image& im : images) {
    if (im.empty()) continue;
    width += im.width;
    height = std::max(height, im.height);
  }
  Image out(width, height, pad);
  int x0 = 0;
  for (const Image& im : images) {
    if (im.empty()) continue;
    const int y0 = (height - im.height) / 2;
    for (int y = 0; y < im.height; ++y)
      std::memcpy(out.pixel(x0, y0 + y), im.pixel(0, y), 4 * static_cast<std::size_t>(im.width));
    x0 += im.width;
  }
  return out;
}

std::vector<Eigen::Vector3f> distinct_colors(std::size_t n) {
  // Golden-ratio hue steps keep consecutive colours apart, but hues come close again after a
  // Fibonacci number of steps (and others); so each colour takes, of 3 values × 3 saturations,
  // the one farthest (in sRGB) from the colours before it (the last kWindow of them, to bound the
  // cost at O(n · kWindow)). Greedy, hence colour i does not depend on n.
  constexpr double kGolden = 0.6180339887498949;
  constexpr std::array<double, 3> kValue = {0.95, 0.75, 0.55};
  constexpr std::array<double, 3> kSaturation = {0.90, 0.60, 0.35};
  constexpr std::size_t kWindow = 128;
  std::vector<Eigen::Vector3f> srgb;
  srgb.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double hue = std::fmod(0.03 + static_cast<double>(i) * kGolden, 1.0);
    Eigen::Vector3f best = Eigen::Vector3f::Zero();
    float best_dist = -1.0F;
    for (double value : kValue) {
      for (double saturation : kSaturation) {
        const Eigen::Vector3f c = hsv_to_rgb(hue, saturation, value);
        float dist = std::numeric_limits<float>::infinity();
        for (std::size_t j = i > kWindow ? i - kWindow : 0; j < i; ++j)
          dist = std::min(dist, (c - srgb[j]).squaredNorm());
        if (dist > best_dist) {
          best_dist = dist;
          best = c;
        }
      }
    }
    srgb.push_back(best);
  }
  std::vector<Eigen::Vector3f> colors;
  colors.reserve(n);
  for (const Eigen::Vector3f& c : srgb)
    colors.emplace_back(srgb_to_linear(c.x()), srgb_to_linear(c.y()), srgb_to_linear(c.z()));
  return colors;
}

namespace {

// `who` names the image in the messages: its file, or the function.
std::vector<std::uint8_t> encode(const Image& image, std::string_view who) {
  if (image.empty())
    throw UsageError(
        fmt::format("{}: cannot write an empty {}x{} image", who, image.width, image.height));
  const std::size_t expected =
      4 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (image.rgba.size() != expected)
    throw UsageError(fmt::format("{}: image holds {} bytes, {}x{} RGBA needs {}", who,
                                 image.rgba.size(), image.width, image.height, expected));
  // libpng's simplified API reports errors through its return value and message (no longjmp
  // through our frames). Its fast mode (zlib level 3, no row filters) encodes the pictures 4–6×
  // faster than stb_image_write's default (level 8, every filter tried per row) at about the
  // same size. One pass into a buffer of the worst-case size avoids encoding twice; beyond
  // kOnePassBytes (a 4096² atlas) a first pass measures instead, so a 16384² texture does not
  // hold a second gigabyte.
  constexpr png_alloc_size_t kOnePassBytes = png_alloc_size_t{64} << 20;
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png.flags = PNG_IMAGE_FLAG_FAST;
  const auto write = [&](void* memory, png_alloc_size_t& size) {
    const int ok = png_image_write_to_memory(&png, memory, &size, 0, image.rgba.data(),
                                             4 * image.width, nullptr);
    const std::string message = png.message;
    png_image_free(&png);
    if (ok == 0 || size == 0) throw Error(fmt::format("{}: PNG encoding failed: {}", who, message));
  };
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  if (size > kOnePassBytes) write(nullptr, size);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  write(bytes.data(), size);
  bytes.resize(static_cast<std::size_t>(size));
  return bytes;
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  const std::vector<std::uint8_t> bytes = encode(image, path);
  io::AtomicFile file(path);
  file.write(bytes.data(), bytes.size());
  file.commit();
}

std::vector<std::uint8_t> encode_png(const Image& image) { return encode(image, "encode_png"); }

}  // namespace rectatlas::render
