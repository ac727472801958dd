// The animated WebP writer: frames decoded back with libwebp's WebPAnimDecoder (count, size,
// timeline, pixels), rejected inputs, no file left behind on failure, and the same bytes twice.

#include <rectatlas/mesh/error.h>
#include <rectatlas/writers/webp.h>

#include <gtest/gtest.h>
#include <webp/demux.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "helpers.h"

namespace rectatlas::io {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 48, kH = 32;

// Frame k: smooth ramps that move with k (lossy WebP keeps them within a few levels), opaque
// except a translucent band whose alpha also changes with k.
render::Image ramp_frame(int k) {
  render::Image f(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int r = std::min(255, 4 * x + 30 * k), g = 6 * y, b = 210 - 3 * x - 2 * y + 8 * k;
      const int a = y >= 24 && y < 28 ? 96 + 32 * k : 255;
      f.set(x, y,
            {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
             static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(a)});
    }
  return f;
}

std::vector<render::Image> ramp_frames(int count) {
  std::vector<render::Image> frames;
  for (int k = 0; k < count; ++k) frames.push_back(ramp_frame(k));
  return frames;
}

struct Decoded {
  int width = 0, height = 0, loop_count = -1, frame_count = 0;
  std::vector<int> end_ms;              //!< when each frame stops showing
  std::vector<render::Image> canvases;  //!< the picture shown, frame by frame
};

Decoded decode(const std::vector<std::uint8_t>& bytes) {
  WebPData data{bytes.data(), bytes.size()};
  WebPAnimDecoderOptions opt;
  EXPECT_NE(WebPAnimDecoderOptionsInit(&opt), 0);
  opt.color_mode = MODE_RGBA;  // straight alpha, as render::Image
  opt.use_threads = 0;
  const std::unique_ptr<WebPAnimDecoder, decltype(&WebPAnimDecoderDelete)> dec(
      WebPAnimDecoderNew(&data, &opt), &WebPAnimDecoderDelete);
  Decoded d;
  if (!dec) {
    ADD_FAILURE() << "WebPAnimDecoderNew rejects the file";
    return d;
  }
  WebPAnimInfo info;
  EXPECT_NE(WebPAnimDecoderGetInfo(dec.get(), &info), 0);
  d.width = static_cast<int>(info.canvas_width);
  d.height = static_cast<int>(info.canvas_height);
  d.loop_count = static_cast<int>(info.loop_count);
  d.frame_count = static_cast<int>(info.frame_count);
  while (WebPAnimDecoderHasMoreFrames(dec.get()) != 0) {
    std::uint8_t* buf = nullptr;
    int timestamp = 0;
    if (WebPAnimDecoderGetNext(dec.get(), &buf, &timestamp) == 0) {
      ADD_FAILURE() << "frame " << d.end_ms.size() << " does not decode";
      break;
    }
    render::Image canvas(d.width, d.height);
    std::memcpy(canvas.rgba.data(), buf, canvas.rgba.size());
    d.end_ms.push_back(timestamp);
    d.canvases.push_back(std::move(canvas));
  }
  return d;
}

TEST(WritersWebp, LosslessRoundTripIsExact) {
  const std::vector<render::Image> frames = ramp_frames(4);
  WebpOptions o;
  o.lossless = true;
  o.frame_ms = 50;
  o.loop_count = 3;
  const Decoded d = decode(encode_animated_webp(frames, o));
  EXPECT_EQ(d.width, kW);
  EXPECT_EQ(d.height, kH);
  EXPECT_EQ(d.loop_count, 3);
  ASSERT_EQ(d.frame_count, 4);
  EXPECT_EQ(d.end_ms, (std::vector<int>{50, 100, 150, 200}));
  ASSERT_EQ(d.canvases.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k)
    EXPECT_TRUE(d.canvases[k].rgba == frames[k].rgba) << "frame " << k;
}

TEST(WritersWebp, LossyRoundTripIsClose) {
  // Lossy WebP is YUV 4:2:0 with the alpha kept losslessly. On these ramps at quality 80 (libwebp
  // 1.2.4) each colour channel is within 14 levels of the frame and 2.0 on average: allowed 24
  // and 3 (a flipped row order or swapped channels is off by 50 and more); alpha is exact.
  const std::vector<render::Image> frames = ramp_frames(5);
  const Decoded d = decode(encode_animated_webp(frames));
  EXPECT_EQ(d.width, kW);
  EXPECT_EQ(d.height, kH);
  EXPECT_EQ(d.loop_count, 0);
  ASSERT_EQ(d.frame_count, 5);
  EXPECT_EQ(d.end_ms, (std::vector<int>{80, 160, 240, 320, 400}));
  ASSERT_EQ(d.canvases.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    int worst = 0;
    double sum = 0.0;
    int worst_alpha = 0;
    for (std::size_t i = 0; i < frames[k].rgba.size(); ++i) {
      const int e = std::abs(int{d.canvases[k].rgba[i]} - int{frames[k].rgba[i]});
      if (i % 4 == 3) {
        worst_alpha = std::max(worst_alpha, e);
        continue;
      }
      worst = std::max(worst, e);
      sum += e;
    }
    const double mean = sum / (3.0 * kW * kH);
    EXPECT_LE(worst, 24) << "frame " << k;
    EXPECT_LE(mean, 3.0) << "frame " << k;
    EXPECT_EQ(worst_alpha, 0) << "frame " << k;
  }
}

TEST(WritersWebp, RepeatedFrameKeepsTheTimeline) {
  // A frame equal to the one before is merged into it: two frames, the first shown for two.
  const std::vector<render::Image> frames = {ramp_frame(0), ramp_frame(0), ramp_frame(1)};
  WebpOptions o;
  o.lossless = true;
  o.frame_ms = 40;
  const Decoded d = decode(encode_animated_webp(frames, o));
  ASSERT_EQ(d.frame_count, 2);
  EXPECT_EQ(d.end_ms, (std::vector<int>{80, 120}));
  ASSERT_EQ(d.canvases.size(), 2U);
  EXPECT_TRUE(d.canvases[0].rgba == frames[0].rgba);
  EXPECT_TRUE(d.canvases[1].rgba == frames[2].rgba);
}

TEST(WritersWebp, SameFramesGiveTheSameBytes) {
  const fs::path dir = test::scratch_dir("webp_same");
  const std::vector<render::Image> frames = ramp_frames(3);
  for (const bool lossless : {false, true}) {
    WebpOptions o;
    o.lossless = lossless;
    const std::vector<std::uint8_t> first = encode_animated_webp(frames, o);
    EXPECT_EQ(encode_animated_webp(frames, o), first);
    const fs::path file = dir / "a.webp";
    write_animated_webp(file.string(), frames, o);
    const std::string written = test::read_all(file);
    EXPECT_TRUE(std::vector<std::uint8_t>(written.begin(), written.end()) == first)
        << (lossless ? "lossless" : "lossy");
  }
  fs::remove_all(dir);
}

// The names in `dir`, to show that nothing (no temporary file) was left there.
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(WritersWebp, BadInputsAreRejected) {
  const fs::path dir = test::scratch_dir("webp_bad");
  const std::string path = (dir / "a.webp").string();
  const auto expect = [&](const std::vector<render::Image>& frames, const WebpOptions& o,
                          const std::string& message) {
    test::expect_usage_error([&] { write_animated_webp(path, frames, o); }, path + ": " + message);
  };
  expect({}, {}, "no frames to write");
  expect({ramp_frame(0), render::Image(kW, kH + 1)}, {}, "frame 1 is 48x33, frame 0 is 48x32");
  expect({ramp_frame(0), render::Image()}, {}, "frame 1 is an empty 0x0 image");
  render::Image short_frame = ramp_frame(1);
  short_frame.rgba.pop_back();
  expect({short_frame}, {}, "frame 0 holds 6143 bytes, 48x32 RGBA needs 6144");
  expect({render::Image(16384, 1)}, {}, "16384x1 frames exceed WebP's 16383 pixels a side");
  WebpOptions o;
  o.frame_ms = 0;
  expect({ramp_frame(0)}, o, "frame time 0 ms is outside 1 .. 16777215");
  o = {};
  o.quality = 100.5f;
  expect({ramp_frame(0)}, o, "quality 100.5 is outside 0 .. 100");
  o = {};
  o.loop_count = -1;
  expect({ramp_frame(0)}, o, "loop count -1 is outside 0 .. 65535");
  o = {};
  o.frame_ms = 1 << 23;
  expect(ramp_frames(256), o, "256 frames of 8388608 ms last longer than WebP's 2147483647 ms");
  EXPECT_TRUE(names_in(dir).empty());
  fs::remove_all(dir);
}

TEST(WritersWebp, FailedWriteLeavesNothingBehind) {
  const fs::path dir = test::scratch_dir("webp_fail");
  const std::vector<render::Image> frames = ramp_frames(2);
  // A folder in the way: the temporary file is written, then cannot be renamed over it.
  fs::create_directory(dir / "taken.webp");
  try {
    write_animated_webp((dir / "taken.webp").string(), frames);
    ADD_FAILURE() << "no error writing over a folder";
  } catch (const UsageError&) {
    ADD_FAILURE() << "a file system failure reported as a usage error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "taken.webp").string() + ": ", 0), 0U) << e.what();
  }
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"taken.webp"});
  EXPECT_TRUE(fs::is_empty(dir / "taken.webp"));
  // No such folder: the temporary file cannot be created.
  EXPECT_THROW(write_animated_webp((dir / "missing" / "a.webp").string(), frames), Error);
  // An existing file is left as it was when the new one fails.
  const fs::path old = dir / "old.webp";
  write_animated_webp(old.string(), frames);
  const std::string before = test::read_all(old);
  EXPECT_THROW(write_animated_webp(old.string(), {}), UsageError);
  EXPECT_EQ(test::read_all(old), before);
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"old.webp", "taken.webp"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rectatlas::io
