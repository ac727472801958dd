// The fluid command's dye texture (apps/rectatlas/dye_picture.h): the documented mapping at known
// concentrations, the row flip, no-chart texels and rejected shapes.

#include <rectatlas/mesh/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dye_picture.h"
#include "helpers.h"

namespace rectatlas::cli {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The sRGB pixel of the mapping written out by hand for one texel.
std::array<std::uint8_t, 4> expected(const std::vector<float>& q, const DyeColours& c = {}) {
  Eigen::Vector3f linear = c.background;
  for (std::size_t k = 0; k < q.size(); ++k)
    linear += std::pow(std::clamp(q[k], 0.0f, 1.0f), 2.2f) * (c.dye[k] - c.background);
  return render::opaque_srgb8(linear.cwiseMax(0.0f).cwiseMin(1.0f));
}

TEST(DyePicture, OneDyeRampAndRowFlip) {
  // A 3 × 2 atlas, bottom row (y = 0) 0, 0.5, 1; top row no chart, −1 (clamped to 0), 2 (to 1).
  const std::vector<float> image = {0.0f, 0.5f, 1.0f, kNaN, -1.0f, 2.0f};
  const render::Image t = dye_texture(image, 1, 3, 2);
  ASSERT_EQ(t.width, 3);
  ASSERT_EQ(t.height, 2);
  const DyeColours c;
  EXPECT_EQ(t.at(0, 1), render::opaque_srgb8(c.background));  // atlas row 0 at the bottom
  EXPECT_EQ(t.at(0, 1), (std::array<std::uint8_t, 4>{33, 33, 39, 255}));
  EXPECT_EQ(t.at(2, 1), render::opaque_srgb8(c.dye[0]));
  EXPECT_EQ(t.at(1, 1), expected({0.5f}));
  EXPECT_EQ(t.at(0, 0), render::opaque_srgb8(c.no_chart));
  EXPECT_EQ(t.at(0, 0), (std::array<std::uint8_t, 4>{124, 124, 124, 255}));
  EXPECT_EQ(t.at(1, 0), t.at(0, 1));
  EXPECT_EQ(t.at(2, 0), t.at(2, 1));
  // Half the concentration, about half the sRGB value of the dye (the 2.2 power).
  const auto full = t.at(2, 1), half = t.at(1, 1);
  EXPECT_NEAR(half[0], 0.5 * full[0], 6.0);
  EXPECT_NEAR(half[1], 0.5 * full[1], 6.0);
}

TEST(DyePicture, ThreeDyesAddAsLight) {
  // One texel per mix: each dye alone, orange + cyan, all three, and a NaN in the last dye.
  const std::vector<float> image = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 1, 1, 1, 0.3f, 0.2f, kNaN};
  const render::Image t = dye_texture(image, 3, 6, 1);
  const DyeColours c;
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(t.at(k, 0), render::opaque_srgb8(c.dye[static_cast<std::size_t>(k)])) << k;
  EXPECT_EQ(t.at(3, 0), expected({1, 1, 0}));
  const auto white_ish = t.at(3, 0);
  for (int ch = 0; ch < 3; ++ch) EXPECT_GE(white_ish[static_cast<std::size_t>(ch)], 240) << ch;
  EXPECT_EQ(t.at(4, 0), expected({1, 1, 1}));
  for (const std::uint8_t v : t.at(4, 0)) EXPECT_GE(v, 245);
  EXPECT_EQ(t.at(5, 0), render::opaque_srgb8(c.no_chart));
}

TEST(DyePicture, BadShapesAreRejected) {
  test::expect_usage_error([] { dye_texture({}, 4, 1, 1); },
                           "dye texture: 4 dye channels, 1 to 3 can be drawn");
  test::expect_usage_error([] { dye_texture({}, 1, 0, 1); },
                           "dye texture: a 0x1 atlas is outside 1 .. 16384 a side");
  test::expect_usage_error(
      [] {
        dye_texture({1, 2, 3}, 2, 2, 1);
      },
      "dye texture: the image holds 3 floats, a 2x1 atlas of 2 dyes needs 4");
}

}  // namespace
}  // namespace rectatlas::cli
