#include <rectatlas/mesh/error.h>
#include <rectatlas/render/render.h>

#include <gtest/gtest.h>
#include <png.h>

#include <rectatlas/render/text.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace rectatlas::render {
namespace {

using Tri = std::array<Index, 3>;

//! Axis-aligned square [x0, x0 + size]² at height z, counter-clockwise seen from +z.
void add_square(std::vector<Eigen::Vector3d>& p, std::vector<Tri>& t, double x0, double size,
                double z) {
  const auto b = static_cast<Index>(p.size());
  p.emplace_back(x0, x0, z);
  p.emplace_back(x0 + size, x0, z);
  p.emplace_back(x0 + size, x0 + size, z);
  p.emplace_back(x0, x0 + size, z);
  t.push_back({b, b + 1, b + 2});
  t.push_back({b, b + 2, b + 3});
}

Mesh unit_square() {
  std::vector<Eigen::Vector3d> p;
  std::vector<Tri> t;
  add_square(p, t, 0.0, 1.0, 0.0);
  return Mesh::from_triangles(std::move(p), t);
}

//! Closed cube [-1, 1]³, two outward triangles per side.
Mesh cube() {
  std::vector<Eigen::Vector3d> p;
  p.reserve(8);
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  const std::vector<Tri> t = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                              {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return Mesh::from_triangles(std::move(p), t);
}

Shader constant(const Eigen::Vector3f& c) {
  return [c](Face, const Eigen::Vector3d&) { return c; };
}

bool is_background(const Image& im, int x, int y, const RenderOptions& o) {
  const auto p = im.at(x, y);
  return p[0] == o.background[0] && p[1] == o.background[1] && p[2] == o.background[2];
}

std::size_t count_foreground(const Image& im, const RenderOptions& o) {
  std::size_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += is_background(im, x, y, o) ? 0 : 1;
  return n;
}

const View kFront{{0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}};
const View kBack{{0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}};

TEST(Render, HeadOnSquareCoversItsArea) {
  RenderOptions o;
  o.width = o.height = 200;
  o.supersample = 1;
  const Image im = render(unit_square(), constant({0.5F, 0.5F, 0.5F}), kFront, o);
  ASSERT_EQ(im.width, 200);
  ASSERT_EQ(im.height, 200);
  ASSERT_EQ(im.rgba.size(), 200U * 200U * 4U);
  // Bounding sphere radius √½; the sphere plus margin spans the image width.
  const double side = 200.0 / (2.0 * std::sqrt(0.5) * (1.0 + o.margin));
  const double expected = side * side;
  EXPECT_NEAR(static_cast<double>(count_foreground(im, o)), expected, 0.02 * expected);
  // Facing the headlight: full brightness, so the pixel is the shader colour's sRGB encoding.
  EXPECT_EQ(im.at(100, 100)[0], linear_to_srgb8(0.5F));
  EXPECT_EQ(im.at(100, 100)[3], 255);
  // Corners of the image lie outside the square.
  EXPECT_TRUE(is_background(im, 2, 2, o));
  EXPECT_TRUE(is_background(im, 197, 197, o));
}

TEST(Render, MultisamplingShadesEachFaceOncePerPixelAndBlendsEdges) {
  // The square's two triangles, one red and one green, meet on the diagonal. With 4 × 4 samples
  // the shader runs once per face seen in a pixel, not per sample; pixels on the diagonal mix
  // the two colours, and pixels on the square's outline mix colour and background.
  RenderOptions o;
  o.width = o.height = 64;
  o.supersample = 4;
  std::size_t calls = 0;
  const Shader shader = [&calls](Face f, const Eigen::Vector3d& b) {
    ++calls;
    EXPECT_NEAR(b.sum(), 1.0, 1e-12);
    EXPECT_GE(b.minCoeff(), 0.0);
    return f.idx() == 0 ? Eigen::Vector3f(1.0F, 0.0F, 0.0F) : Eigen::Vector3f(0.0F, 1.0F, 0.0F);
  };
  const Image im = render(unit_square(), shader, kFront, o);
  std::size_t mixed = 0, edge = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto p = im.at(x, y);
      if (p[0] > 0 && p[1] > 0 && p[2] == 0) ++mixed;
      if (p[2] > 0 && p[2] < 255) ++edge;
    }
  const std::size_t covered = count_foreground(im, o);
  EXPECT_GE(calls, covered);
  EXPECT_LE(calls, covered + mixed + 64);  // only diagonal pixels see both faces
  EXPECT_GT(mixed, 20U);
  EXPECT_GT(edge, 100U);
}

TEST(Render, BackOfOpenSurfaceIsLit) {
  RenderOptions o;
  o.width = o.height = 64;
  for (bool smooth : {true, false}) {
    o.smooth_shading = smooth;
    const Image front = render(unit_square(), constant({0.5F, 0.5F, 0.5F}), kFront, o);
    const Image back = render(unit_square(), constant({0.5F, 0.5F, 0.5F}), kBack, o);
    EXPECT_EQ(back.at(32, 32), front.at(32, 32)) << "smooth " << smooth;
  }
}

TEST(Render, NotMirrored) {
  // The triangle (0,0) (1,0) (1,1) lies below the diagonal y = x: seen along -z with +y up it
  // covers the lower right of the picture; seen from behind (along +z) the lower left.
  const std::array<Tri, 1> tri = {Tri{0, 1, 2}};
  const Mesh m = Mesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, tri);
  RenderOptions o;
  o.width = o.height = 100;
  const Image front = render(m, constant({1.0F, 0.0F, 0.0F}), kFront, o);
  EXPECT_FALSE(is_background(front, 75, 75, o));  // lower right (row 0 is the top)
  EXPECT_TRUE(is_background(front, 25, 25, o));   // upper left
  const Image back = render(m, constant({1.0F, 0.0F, 0.0F}), kBack, o);
  EXPECT_FALSE(is_background(back, 25, 75, o));
  EXPECT_TRUE(is_background(back, 75, 25, o));
}

TEST(Render, DepthBufferShowsNearerFace) {
  // Square A at z = 0, square B (smaller, centred) at z = 0.5, in both face orders.
  for (bool b_first : {false, true}) {
    std::vector<Eigen::Vector3d> p;
    std::vector<Tri> t;
    if (b_first) add_square(p, t, 0.25, 0.5, 0.5);
    add_square(p, t, 0.0, 1.0, 0.0);
    if (!b_first) add_square(p, t, 0.25, 0.5, 0.5);
    const Mesh m = Mesh::from_triangles(std::move(p), t);
    const Index first_b = b_first ? 0 : 2;
    const Shader shader = [first_b](Face f, const Eigen::Vector3d&) {
      const bool is_b = f.idx() == first_b || f.idx() == first_b + 1;
      return is_b ? Eigen::Vector3f(0.0F, 1.0F, 0.0F) : Eigen::Vector3f(1.0F, 0.0F, 0.0F);
    };
    RenderOptions o;
    o.width = o.height = 100;
    const Image front = render(m, shader, kFront, o);  // camera on +z: B is nearer
    EXPECT_GT(front.at(50, 50)[1], 200) << "b_first " << b_first;
    EXPECT_EQ(front.at(50, 50)[0], 0);
    EXPECT_GT(front.at(50, 15)[0], 200);             // only A there
    const Image back = render(m, shader, kBack, o);  // camera on -z: A hides B
    EXPECT_GT(back.at(50, 50)[0], 200) << "b_first " << b_first;
    EXPECT_EQ(back.at(50, 50)[1], 0);
  }
}

TEST(Render, CubeFillsTheCentreFromDefaultViews) {
  const Mesh c = cube();
  RenderOptions o;
  o.width = 120;
  o.height = 90;
  const std::vector<View> views = default_views(2);
  ASSERT_EQ(views.size(), 2U);
  for (const View& v : views) {
    const Image im = render(c, constant({0.8F, 0.8F, 0.8F}), v, o);
    EXPECT_FALSE(is_background(im, 60, 45, o));
    EXPECT_TRUE(is_background(im, 1, 1, o));
    // No cracks along the cube's edges: the foreground has no background hole inside it.
    for (int y = 40; y <= 50; ++y)
      for (int x = 50; x <= 70; ++x) EXPECT_FALSE(is_background(im, x, y, o)) << x << "," << y;
  }
  EXPECT_EQ(default_views(5).size(), 5U);
  EXPECT_TRUE(default_views(0).empty());
  EXPECT_THROW(default_views(-1), UsageError);
}

TEST(Render, FanHasNoCracks) {
  // A fan of thin triangles around the centre: a sample missed along a shared edge would show
  // the background inside the disk.
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}};
  std::vector<Tri> t;
  const int n = 97;
  t.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    p.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  for (int i = 0; i < n; ++i)
    t.push_back({0, static_cast<Index>(1 + i), static_cast<Index>(1 + (i + 1) % n)});
  const Mesh m = Mesh::from_triangles(std::move(p), t);
  RenderOptions o;
  o.width = o.height = 151;
  o.supersample = 1;
  const Image im = render(m, constant({0.2F, 0.4F, 0.6F}), kFront, o);
  const double r = 0.5 * 151 / 1.05;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const double dx = x + 0.5 - 75.5, dy = y + 0.5 - 75.5;
      if (std::hypot(dx, dy) < 0.9 * r) {
        ASSERT_FALSE(is_background(im, x, y, o)) << x << "," << y;
      }
    }
}

TEST(Render, Deterministic) {
  const Mesh c = cube();
  const std::vector<Eigen::Vector3f> colors = distinct_colors(c.num_faces());
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.outline_faces = true;
  const View v = default_views(2)[0];
  const Image a = render_face_colors(c, colors, v, o);
  const Image b = render_face_colors(c, colors, v, o);
  EXPECT_EQ(a.rgba, b.rgba);
  const Image d = render_face_colors(c, colors, v, o);
  EXPECT_EQ(a.rgba, d.rgba);
}

TEST(Render, FaceColorsAreShown) {
  const std::vector<Eigen::Vector3f> colors = {{1.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
  RenderOptions o;
  o.width = o.height = 100;
  o.ambient = 1.0;  // unshaded: exact colours
  const Image im = render_face_colors(unit_square(), colors, kFront, o);
  // Face 0 = (0,0) (1,0) (1,1): lower right; face 1: upper left.
  EXPECT_EQ(im.at(75, 75), (std::array<std::uint8_t, 4>{255, 0, 0, 255}));
  EXPECT_EQ(im.at(25, 25), (std::array<std::uint8_t, 4>{0, 0, 255, 255}));
  EXPECT_THROW(render_face_colors(unit_square(), std::span(colors).first(1), kFront, o),
               UsageError);
}

TEST(Render, OutlinesDarkenEdgesOnly) {
  RenderOptions o;
  o.width = o.height = 100;
  o.ambient = 1.0;
  o.outline_faces = true;
  o.outline_width = 3.0;
  const Image im = render(unit_square(), constant({1.0F, 1.0F, 1.0F}), kFront, o);
  EXPECT_EQ(im.at(30, 60)[0], 255);  // inside a face
  EXPECT_LT(im.at(50, 50)[0], 230);  // on the diagonal edge between the two faces
}

TEST(Render, RejectsBadOptions) {
  RenderOptions o;
  o.supersample = 0;
  EXPECT_THROW(render(unit_square(), constant({1, 1, 1}), kFront, o), UsageError);
  o = {};
  o.width = 0;
  EXPECT_THROW(render(unit_square(), constant({1, 1, 1}), kFront, o), UsageError);
  EXPECT_THROW(render(unit_square(), constant({1, 1, 1}), View{{0, 0, 0}, {0, 1, 0}}), UsageError);
  EXPECT_THROW(render(unit_square(), Shader(), kFront), UsageError);
}

TEST(Render, DegenerateUpAndEmptyMesh) {
  RenderOptions o;
  o.width = o.height = 50;
  // up parallel to the direction: still a picture.
  const Image im = render(cube(), constant({0.2F, 0.2F, 1.0F}), View{{0, 1, 0}, {0, 1, 0}}, o);
  EXPECT_FALSE(is_background(im, 25, 25, o));
  const Image empty = render(Mesh(), constant({1, 1, 1}), kFront, o);
  EXPECT_EQ(count_foreground(empty, o), 0U);
}

TEST(Render, NonFinitePositionOfAFaceIsAUsageError) {
  RenderOptions o;
  o.width = o.height = 20;
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (Index corner = 0; corner < 4; ++corner) {
      Mesh m = unit_square();
      m.position(Vertex(corner)).y() = bad;
      EXPECT_THROW(render(m, constant({1, 1, 1}), kFront, o), UsageError) << bad << " " << corner;
      const std::vector<View> views = {kFront, kBack};
      EXPECT_THROW(render_views(m, constant({1, 1, 1}), views, o), UsageError) << bad;
    }
  }
  // A vertex no face uses is neither framed nor drawn, whatever its position.
  std::vector<Eigen::Vector3d> p;
  std::vector<Tri> t;
  add_square(p, t, 0.0, 1.0, 0.0);
  p.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  const Mesh m = Mesh::from_triangles(std::move(p), t);
  EXPECT_EQ(render(m, constant({1, 1, 1}), kFront, o).rgba,
            render(unit_square(), constant({1, 1, 1}), kFront, o).rgba);
}

TEST(Render, ViewsAreTheImagesOfRenderOneByOne) {
  const Mesh c = cube();
  const std::vector<Eigen::Vector3f> colors = distinct_colors(c.num_faces());
  const Shader shader = [&](Face f, const Eigen::Vector3d&) { return colors[f.idx()]; };
  RenderOptions o;
  o.width = 90;
  o.height = 70;
  for (const bool smooth : {true, false}) {
    o.smooth_shading = smooth;
    const std::vector<View> views = default_views(3);
    const std::vector<Image> all = render_views(c, shader, views, o);
    ASSERT_EQ(all.size(), views.size());
    for (std::size_t i = 0; i < views.size(); ++i)
      EXPECT_EQ(all[i].rgba, render(c, shader, views[i], o).rgba) << i << " " << smooth;
  }
  EXPECT_TRUE(render_views(c, shader, {}, o).empty());
  const std::vector<Image> none = render_views(Mesh(), shader, default_views(2), o);
  ASSERT_EQ(none.size(), 2U);
  EXPECT_EQ(count_foreground(none[1], o), 0U);
  const std::vector<View> bad = {kFront, View{{0, 0, 0}, {0, 1, 0}}};
  EXPECT_THROW(render_views(c, shader, bad, o), UsageError);
  EXPECT_THROW(render_views(c, Shader(), default_views(2), o), UsageError);
}

TEST(Render, DistinctColorsAreSeparated) {
  const std::vector<Eigen::Vector3f> c = distinct_colors(50);
  ASSERT_EQ(c.size(), 50U);
  double min_dist = 1e9;
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(c[i][k], 0.0F);
      EXPECT_LE(c[i][k], 1.0F);
    }
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      // Distance between the displayed (sRGB, 0..255) colours.
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double d = linear_to_srgb8(c[i][k]) - linear_to_srgb8(c[j][k]);
        d2 += d * d;
      }
      min_dist = std::min(min_dist, std::sqrt(d2));
    }
  }
  EXPECT_GT(min_dist, 40.0);
  EXPECT_EQ(distinct_colors(10)[7], c[7]);  // colour i does not depend on n
}

TEST(Render, HconcatPadsAndPlaces) {
  const Image a(3, 4, {10, 20, 30, 255});
  const Image b(2, 2, {40, 50, 60, 255});
  const std::array<Image, 2> both = {a, b};
  const Image ab = hconcat(both, {0, 0, 0, 0});
  ASSERT_EQ(ab.width, 5);
  ASSERT_EQ(ab.height, 4);
  EXPECT_EQ(ab.at(2, 3), a.at(0, 0));
  EXPECT_EQ(ab.at(3, 0), (std::array<std::uint8_t, 4>{0, 0, 0, 0}));  // padding above b
  EXPECT_EQ(ab.at(4, 1), b.at(0, 0));
  EXPECT_EQ(ab.at(3, 2), b.at(0, 0));
  EXPECT_EQ(ab.at(3, 3), (std::array<std::uint8_t, 4>{0, 0, 0, 0}));  // padding below b
  EXPECT_TRUE(hconcat({}).empty());
}

TEST(Render, SrgbRoundTrip) {
  for (int i = 0; i < 256; ++i)
    EXPECT_EQ(linear_to_srgb8(srgb8_to_linear(static_cast<std::uint8_t>(i))), i);
  EXPECT_EQ(linear_to_srgb8(-1.0F), 0);
  EXPECT_EQ(linear_to_srgb8(2.0F), 255);
  EXPECT_EQ(linear_to_srgb8(std::nanf("")), 0);
}

TEST(Render, WritePngHeader) {
  const Image im(37, 21, {1, 2, 3, 255});
  const std::string path =
      (std::filesystem::temp_directory_path() / "rectatlas_test_render.png").string();
  write_png(path, im);
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  ASSERT_TRUE(in);
  const std::array<unsigned char, 8> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(head[i], signature[i]) << i;
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(head.data()) + 12, 4), "IHDR");
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t{head[at]} << 24) | (std::uint32_t{head[at + 1]} << 16) |
           (std::uint32_t{head[at + 2]} << 8) | std::uint32_t{head[at + 3]};
  };
  EXPECT_EQ(be32(16), 37U);
  EXPECT_EQ(be32(20), 21U);
  in.close();
  std::filesystem::remove(path);
  EXPECT_THROW(write_png(path, Image()), UsageError);
  EXPECT_THROW(write_png("/nonexistent-dir/x.png", im), Error);
}

// The PNG decoded by libpng's simplified API, as RGBA8 rows top to bottom.
std::vector<std::uint8_t> decode_png(const std::vector<std::uint8_t>& bytes, int& w, int& h) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()) == 0) return {};
  png.format = PNG_FORMAT_RGBA;
  w = static_cast<int>(png.width);
  h = static_cast<int>(png.height);
  std::vector<std::uint8_t> out(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, out.data(), 0, nullptr) == 0) out.clear();
  png_image_free(&png);
  return out;
}

TEST(Render, PngRoundTripsSmallAndLargeImages) {
  // 37 × 21 is encoded in one pass; 4100 × 4100 (67 MB of RGBA) is first measured, then
  // encoded. Both decode to the same bytes, alpha included.
  for (const auto& [w, h] : {std::pair{37, 21}, std::pair{4100, 4100}}) {
    Image im(w, h, {0, 0, 0, 0});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        im.set(x, y,
               {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y),
                static_cast<std::uint8_t>((x * 7) ^ (y * 3)), static_cast<std::uint8_t>(x + y)});
    const std::vector<std::uint8_t> bytes = encode_png(im);
    int dw = 0, dh = 0;
    const std::vector<std::uint8_t> back = decode_png(bytes, dw, dh);
    EXPECT_EQ(dw, w);
    EXPECT_EQ(dh, h);
    EXPECT_TRUE(back == im.rgba) << w << "x" << h;
    EXPECT_LT(bytes.size(), im.rgba.size()) << w << "x" << h;
  }
}

int count_colour(const Image& im, std::array<std::uint8_t, 4> c) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += im.at(x, y) == c ? 1 : 0;
  return n;
}

TEST(Render, LabelsDrawTheirDigits) {
  const std::array<std::uint8_t, 4> ink{0, 0, 0, 255}, paper{255, 255, 0, 255};
  const auto draw = [&](const std::string& text, int scale) {
    Image im(40, 30, {255, 255, 255, 255});
    draw_label(im, 20, 15, text, scale, ink, paper);
    return im;
  };
  // The glyphs of 1 and 8 have 10 and 17 pixels; at scale 2 each is a 2 x 2 block.
  EXPECT_EQ(count_colour(draw("1", 2), ink), 40);
  EXPECT_EQ(count_colour(draw("8", 2), ink), 68);
  EXPECT_EQ(count_colour(draw("18", 1), ink), 27);
  const std::array<int, 2> size = label_size("18", 2);
  EXPECT_EQ(size[0], 26);
  EXPECT_EQ(size[1], 18);
  EXPECT_EQ(count_colour(draw("18", 2), ink) + count_colour(draw("18", 2), paper), 26 * 18);
  std::set<std::string> shapes;
  for (char d = '0'; d <= '9'; ++d) {
    const Image im = draw(std::string(1, d), 1);
    shapes.insert(std::string(im.rgba.begin(), im.rgba.end()));
  }
  EXPECT_EQ(shapes.size(), 10U) << "two digits look the same";
  // Clipped at the image edge, not written out of bounds.
  Image corner(6, 6, {255, 255, 255, 255});
  draw_label(corner, 0, 0, "123", 3, ink, paper);
  EXPECT_GT(count_colour(corner, paper) + count_colour(corner, ink), 0);
}

}  // namespace
}  // namespace rectatlas::render
