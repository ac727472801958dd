#pragma once
// Numbers drawn into pictures (chart ids on the atlas layout) with a 5 × 7 pixel digit font:
// no font library is needed for ten glyphs.

#include <rectatlas/render/render.h>

#include <array>
#include <cstdint>
#include <string>

namespace rectatlas::render {

//! Pixel size of `text` (digits only) at `scale` picture pixels per font pixel, with a one
//! font-pixel margin all round: {width, height}.
std::array<int, 2> label_size(const std::string& text, int scale);

//! Draws `text` (digits only; other characters are skipped as blanks) centred on (cx, cy), in
//! `ink` on a `paper` box of label_size(); clipped to the image.
void draw_label(Image& image, int cx, int cy, const std::string& text, int scale,
                std::array<std::uint8_t, 4> ink, std::array<std::uint8_t, 4> paper);

}  // namespace rectatlas::render
