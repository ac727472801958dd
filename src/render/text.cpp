#include <rectatlas/render/text.h>

#include <algorithm>

namespace rectatlas::render {
namespace {

// Rows top to bottom, bit 4 the leftmost column.
constexpr std::uint8_t kDigits[10][7] = {
    {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}, {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}, {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},
    {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}, {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},
    {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},
    {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}, {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C},
};

constexpr int kAdvance = 6;  // 5 columns and a blank one

void fill(Image& image, int x0, int y0, int x1, int y1, std::array<std::uint8_t, 4> c) {
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) image.set(x, y, c);
}

}  // namespace

std::array<int, 2> label_size(const std::string& text, int scale) {
  const int n = static_cast<int>(text.size());
  return {(n * kAdvance + 1) * scale, 9 * scale};
}

void draw_label(Image& image, int cx, int cy, const std::string& text, int scale,
                std::array<std::uint8_t, 4> ink, std::array<std::uint8_t, 4> paper) {
  if (scale < 1 || text.empty()) return;
  const std::array<int, 2> size = label_size(text, scale);
  const int x0 = cx - size[0] / 2, y0 = cy - size[1] / 2;
  fill(image, x0, y0, x0 + size[0], y0 + size[1], paper);
  for (std::size_t c = 0; c < text.size(); ++c) {
    if (text[c] < '0' || text[c] > '9') continue;
    const auto& glyph = kDigits[text[c] - '0'];
    const int gx = x0 + (1 + static_cast<int>(c) * kAdvance) * scale, gy = y0 + scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if ((glyph[row] >> (4 - col)) & 1)
          fill(image, gx + col * scale, gy + row * scale, gx + (col + 1) * scale,
               gy + (row + 1) * scale, ink);
  }
}

}  // namespace rectatlas::render
