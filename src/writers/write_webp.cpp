// Animated WebP through libwebp's WebPAnimEncoder: each frame imported as ARGB, the encoder
// picks per frame the smallest of a key frame and a sub-rectangle over the previous one.

#include <rectatlas/mesh/error.h>
#include <rectatlas/writers/webp.h>

#include <fmt/format.h>

#include <webp/encode.h>
#include <webp/mux.h>

#include <climits>
#include <cstddef>
#include <memory>

#include <rectatlas/io/atomic_file.h>

namespace rectatlas::io {

namespace {

constexpr int kMaxFrameMs = (1 << 24) - 1;  // the 24-bit duration field of an ANMF chunk
constexpr int kMaxLoopCount = 65535;        // the 16-bit loop count of the ANIM chunk

void check_options(const WebpOptions& o, const std::string& who) {
  if (o.frame_ms < 1 || o.frame_ms > kMaxFrameMs)
    throw UsageError(
        fmt::format("{}: frame time {} ms is outside 1 .. {}", who, o.frame_ms, kMaxFrameMs));
  if (!(o.quality >= 0.0f && o.quality <= 100.0f))
    throw UsageError(fmt::format("{}: quality {} is outside 0 .. 100", who, o.quality));
  if (o.loop_count < 0 || o.loop_count > kMaxLoopCount)
    throw UsageError(
        fmt::format("{}: loop count {} is outside 0 .. {}", who, o.loop_count, kMaxLoopCount));
}

void check_frames(std::span<const render::Image> frames, int frame_ms, const std::string& who) {
  if (frames.empty()) throw UsageError(fmt::format("{}: no frames to write", who));
  const int w = frames[0].width, h = frames[0].height;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const render::Image& f = frames[i];
    if (f.empty())
      throw UsageError(
          fmt::format("{}: frame {} is an empty {}x{} image", who, i, f.width, f.height));
    if (f.width != w || f.height != h)
      throw UsageError(
          fmt::format("{}: frame {} is {}x{}, frame 0 is {}x{}", who, i, f.width, f.height, w, h));
    const std::size_t expected =
        4 * static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height);
    if (f.rgba.size() != expected)
      throw UsageError(fmt::format("{}: frame {} holds {} bytes, {}x{} RGBA needs {}", who, i,
                                   f.rgba.size(), f.width, f.height, expected));
  }
  if (frames.size() > static_cast<std::size_t>(INT_MAX / frame_ms))
    throw UsageError(fmt::format("{}: {} frames of {} ms last longer than WebP's {} ms", who,
                                 frames.size(), frame_ms, INT_MAX));
  if (w > WEBP_MAX_DIMENSION || h > WEBP_MAX_DIMENSION)
    throw UsageError(fmt::format("{}: {}x{} frames exceed WebP's {} pixels a side", who, w, h,
                                 WEBP_MAX_DIMENSION));
}

struct EncoderDeleter {
  void operator()(WebPAnimEncoder* e) const { WebPAnimEncoderDelete(e); }
};
struct PictureDeleter {
  void operator()(WebPPicture* p) const { WebPPictureFree(p); }
};
struct DataDeleter {
  void operator()(WebPData* d) const { WebPDataClear(d); }
};

}  // namespace

std::vector<std::uint8_t> encode_animated_webp(std::span<const render::Image> frames,
                                               const WebpOptions& options, const std::string& who) {
  check_options(options, who);
  check_frames(frames, options.frame_ms, who);
  const int w = frames[0].width, h = frames[0].height;

  WebPAnimEncoderOptions anim;
  if (WebPAnimEncoderOptionsInit(&anim) == 0)
    throw Error(fmt::format("{}: libwebp's animation encoder version does not match", who));
  anim.anim_params.loop_count = options.loop_count;
  // Transparent black under frames with alpha: what a browser shows before the first frame.
  anim.anim_params.bgcolor = 0x00000000;
  const std::unique_ptr<WebPAnimEncoder, EncoderDeleter> encoder(WebPAnimEncoderNew(w, h, &anim));
  if (!encoder) throw Error(fmt::format("{}: cannot create the WebP animation encoder", who));

  WebPConfig config;
  if (WebPConfigInit(&config) == 0)
    throw Error(fmt::format("{}: libwebp's encoder version does not match", who));
  config.lossless = options.lossless ? 1 : 0;
  config.quality = options.quality;
  // Lossless keeps the colour under fully transparent pixels too, so decoding gives the frame.
  config.exact = options.lossless ? 1 : 0;
  if (WebPValidateConfig(&config) == 0)
    throw UsageError(fmt::format("{}: libwebp rejects the encoder settings", who));

  const auto add = [&](WebPPicture* picture, int timestamp) {
    if (WebPAnimEncoderAdd(encoder.get(), picture, timestamp,
                           picture != nullptr ? &config : nullptr) == 0)
      throw Error(fmt::format("{}: WebP encoding failed at {} ms: {}", who, timestamp,
                              WebPAnimEncoderGetError(encoder.get())));
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    WebPPicture picture;
    if (WebPPictureInit(&picture) == 0)
      throw Error(fmt::format("{}: libwebp's picture version does not match", who));
    picture.width = w;
    picture.height = h;
    picture.use_argb = 1;  // the animation encoder works on ARGB frames
    const std::unique_ptr<WebPPicture, PictureDeleter> owned(&picture);
    if (WebPPictureImportRGBA(&picture, frames[i].rgba.data(), 4 * w) == 0)
      throw Error(fmt::format("{}: cannot import frame {} (out of memory)", who, i));
    add(&picture, static_cast<int>(i) * options.frame_ms);
  }
  // A last, empty call sets the final frame's duration.
  add(nullptr, static_cast<int>(frames.size()) * options.frame_ms);

  WebPData data;
  WebPDataInit(&data);
  const std::unique_ptr<WebPData, DataDeleter> owned_data(&data);
  if (WebPAnimEncoderAssemble(encoder.get(), &data) == 0)
    throw Error(
        fmt::format("{}: WebP assembly failed: {}", who, WebPAnimEncoderGetError(encoder.get())));
  return {data.bytes, data.bytes + data.size};
}

void write_animated_webp(const std::string& path, std::span<const render::Image> frames,
                         const WebpOptions& options) {
  const std::vector<std::uint8_t> bytes = encode_animated_webp(frames, options, path);
  AtomicFile file(path);
  file.write(bytes.data(), bytes.size());
  file.commit();
}

}  // namespace rectatlas::io
