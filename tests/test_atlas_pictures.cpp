// The atlas pictures: the stretch heat map's colours (paper Fig. 7: red over-, blue
// under-sampled) and the layout's chart ids.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/pictures.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>

namespace rectatlas {
namespace {

struct Cube {
  chart::ChartSet cs;
  atlas::Atlas packed;
};

Cube cube_atlas() {
  chart::ChartOptions o;
  o.texels_per_unit = 16.0;
  cluster::ClusterOptions co;
  co.max_chart_radius = 0.0;
  const Mesh m = shapes::cube(8);
  Cube c{chart::parameterize(m, cluster::cluster(m, co), o), {}};
  c.packed = atlas::pack(c.cs.rectangles);
  return c;
}

// The picture's colour at the centre of chart k's block (pictures are drawn at scale 1 here).
std::array<std::uint8_t, 4> centre(const render::Image& im, const Cube& c, std::size_t k) {
  const auto size = atlas::block_size(c.packed.charts[k], c.cs.rectangles[k]);
  const auto x = c.packed.charts[k].x + size[0] / 2;
  const auto y = c.packed.charts[k].y + size[1] / 2;
  return im.at(static_cast<int>(x), static_cast<int>(c.packed.height - 1 - y));
}

TEST(AtlasPictures, StretchColoursFollowTheSampling) {
  Cube c = cube_atlas();
  ASSERT_EQ(c.cs.rectangles.size(), 6U);
  const render::Image even = atlas::stretch_picture(c.cs, c.packed);
  for (std::size_t k = 0; k < 6; ++k) {
    const auto p = centre(even, c, k);
    EXPECT_EQ(p[0], p[2]) << "an isometric chart is not white";
    EXPECT_GT(p[1], 240);
  }
  // Chart 0's faces shrunk to a quarter of their texels: each covers four times the surface.
  for (std::size_t f = 0; f < c.cs.corner_uv.size(); ++f)
    if (c.cs.clustering.face_cluster[f] == 0)
      for (auto& t : c.cs.corner_uv[f]) t *= 0.5;
  const render::Image skewed = atlas::stretch_picture(c.cs, c.packed);
  const auto rectangle_pixel = [&](std::size_t k) {
    // A quarter of the way into the rectangle: inside the shrunk faces of chart 0 too.
    const Eigen::Vector2d q =
        atlas::atlas_position(c.packed.charts[k], c.cs.rectangles[k],
                              {0.25 * static_cast<double>(c.cs.rectangles[k].width),
                               0.25 * static_cast<double>(c.cs.rectangles[k].height)});
    return skewed.at(static_cast<int>(q.x()), static_cast<int>(c.packed.height - 1 - q.y()));
  };
  const auto under = rectangle_pixel(0), over = rectangle_pixel(1);
  EXPECT_GT(under[2], under[0] + 50) << "the under-sampled chart is not blue";
  // The other charts now sample the surface a little more densely than the mean (by 8/7).
  EXPECT_EQ(over[0], 255);
  EXPECT_LT(over[2], 250) << "an over-sampled chart is not red";
  EXPECT_EQ(over[1], over[2]);
}

// Beyond max_baked_pixels the preview draws its checker in texel space instead of baking.
TEST(AtlasPictures, LargeAtlasesArePreviewedWithoutBaking) {
  const Cube c = cube_atlas();
  atlas::PictureOptions o;
  o.view_size = 64;
  const render::Image baked = atlas::preview_picture(c.cs, c.packed, o);
  o.max_baked_pixels = 1.0;
  const render::Image texel = atlas::preview_picture(c.cs, c.packed, o);
  EXPECT_EQ(texel.width, baked.width);
  EXPECT_EQ(texel.height, baked.height);
  EXPECT_NE(texel.rgba, baked.rgba) << "the fallback is the baked preview";
  const std::array<std::uint8_t, 4> white{255, 255, 255, 255};
  int drawn = 0;
  for (int y = 0; y < texel.height; ++y)
    for (int x = 0; x < texel.width; ++x) drawn += texel.at(x, y) != white ? 1 : 0;
  EXPECT_GT(drawn, texel.width * texel.height / 10) << "the fallback draws no mesh";
}

TEST(AtlasPictures, LayoutShowsEveryChartId) {
  const Cube c = cube_atlas();
  const render::Image im = atlas::layout_picture(c.cs, c.packed);
  // Each block's centre holds its label: white paper or dark ink, not the chart's colour.
  for (std::size_t k = 0; k < c.cs.rectangles.size(); ++k) {
    const auto p = centre(im, c, k);
    const bool label =
        (p[0] == 255 && p[1] == 255 && p[2] == 255) || (p[0] == 20 && p[1] == 20 && p[2] == 20);
    EXPECT_TRUE(label) << "chart " << k << " has no id at its centre";
  }
}

}  // namespace
}  // namespace rectatlas
