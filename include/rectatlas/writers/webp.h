#pragma once
//! \file webp.h
//! \brief Frames as one animated WebP (libwebp's WebPAnimEncoder), a file a browser plays.
//!
//! Written through a temporary file renamed over the target (io/atomic_file.h), so a failed
//! write never leaves a partial file or touches an existing one. The same frames and options
//! give the same bytes (the encoder runs on one thread).

#include <rectatlas/render/render.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rectatlas::io {

struct WebpOptions {
  int frame_ms = 80;      //!< display time per frame in milliseconds, 1 .. 2²⁴ − 1
  bool lossless = false;  //!< lossy by default: dye previews come out about 9× smaller
  float quality = 80.0f;  //!< lossy quality 0 .. 100; lossless: effort, 100 the smallest file
  int loop_count = 0;     //!< the loops a player shows, 0 .. 65535; 0: loop forever
};

//! The frames (all the same size, RGBA8 with straight alpha, row 0 at the top, as render::Image
//! holds them) as the bytes of one animated WebP, frame i shown from i · frame_ms for frame_ms.
//! A frame equal to the one before it is merged into it (one frame shown twice as long), so a
//! decoder may count fewer frames but sees the same pictures at the same times.
//! \throws UsageError for no frames, an empty frame, one whose rgba size does not match, frames
//! of different sizes, sizes beyond WebP's 16383 a side, options out of range, or more than
//! 2³¹ − 1 ms in all; Error when libwebp fails. `who` names the output in the messages.
std::vector<std::uint8_t> encode_animated_webp(std::span<const render::Image> frames,
                                               const WebpOptions& options = {},
                                               const std::string& who = "animated WebP");

//! encode_animated_webp() into the file `path` (named in the messages).
//! \throws as encode_animated_webp(), and Error when the file cannot be written.
void write_animated_webp(const std::string& path, std::span<const render::Image> frames,
                         const WebpOptions& options = {});

}  // namespace rectatlas::io
