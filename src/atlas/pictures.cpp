#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/atlas/pictures.h>
#include <rectatlas/atlas/texture.h>
#include <rectatlas/chart/border_table.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/param/stretch.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/render/text.h>

namespace rectatlas::atlas {
namespace {

using Color = Eigen::Vector3f;

// Atlas pixels scaled into a picture of at most max_side pixels a side, row 0 at the top.
struct Canvas {
  render::Image image;
  double scale = 1.0;
  std::int64_t atlas_height = 0;

  Canvas(const Atlas& a, int max_side) : atlas_height(a.height) {
    if (max_side < 1) throw UsageError("atlas pictures: max_side must be >= 1");
    scale = std::min(1.0, static_cast<double>(max_side) /
                              static_cast<double>(std::max<std::int64_t>({a.width, a.height, 1})));
    image = render::Image(std::max(1, static_cast<int>(std::ceil(a.width * scale))),
                          std::max(1, static_cast<int>(std::ceil(a.height * scale))),
                          {255, 255, 255, 255});
  }
  Eigen::Vector2d to_image(double ax, double ay) const {
    return {ax * scale, (static_cast<double>(atlas_height) - ay) * scale};
  }
  void fill_box(double x0, double y0, double x1, double y1, const std::array<std::uint8_t, 4>& c) {
    const Eigen::Vector2d a = to_image(x0, y1), b = to_image(x1, y0);
    for (int y = std::max(0, static_cast<int>(a.y()));
         y < std::min(image.height, static_cast<int>(std::ceil(b.y()))); ++y)
      for (int x = std::max(0, static_cast<int>(a.x()));
           x < std::min(image.width, static_cast<int>(std::ceil(b.x()))); ++x)
        image.set(x, y, c);
  }
  // Fills pixels whose centres lie in the triangle (atlas pixel coordinates).
  void fill_triangle(const std::array<Eigen::Vector2d, 3>& t,
                     const std::array<std::uint8_t, 4>& c) {
    std::array<Eigen::Vector2d, 3> q;
    for (int k = 0; k < 3; ++k) q[k] = to_image(t[k].x(), t[k].y());
    const double lx = std::min({q[0].x(), q[1].x(), q[2].x()}),
                 hx = std::max({q[0].x(), q[1].x(), q[2].x()});
    const double ly = std::min({q[0].y(), q[1].y(), q[2].y()}),
                 hy = std::max({q[0].y(), q[1].y(), q[2].y()});
    const auto edge = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double x, double y) {
      return mesh::orient2(a, b, Eigen::Vector2d(x, y));
    };
    const double area = edge(q[0], q[1], q[2].x(), q[2].y());
    if (area == 0.0) return;
    for (int y = std::max(0, static_cast<int>(std::floor(ly)));
         y <= std::min(image.height - 1, static_cast<int>(hy)); ++y) {
      // Only the pixels of the row near the triangle: a sliver's bounding box may be a chart.
      const auto [lo, hi] = detail::triangle_row_span(q, y + 0.5);
      const int first =
          std::max({0, static_cast<int>(std::floor(lx)), static_cast<int>(std::floor(lo - 1.5))});
      const int last =
          std::min({image.width - 1, static_cast<int>(hx), static_cast<int>(std::ceil(hi + 0.5))});
      for (int x = first; x <= last; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double e0 = edge(q[1], q[2], px, py) / area, e1 = edge(q[2], q[0], px, py) / area;
        const double e2 = 1.0 - e0 - e1;
        if (e0 >= -1e-9 && e1 >= -1e-9 && e2 >= -1e-9) image.set(x, y, c);
      }
    }
  }
};

// Each face's corners in atlas pixel coordinates, shifted by half a pixel so samples sit at
// pixel centres.
std::array<Eigen::Vector2d, 3> face_pixels(const chart::ChartSet& cs, const Atlas& a,
                                           std::size_t f) {
  const Index k = cs.clustering.face_cluster[f];
  std::array<Eigen::Vector2d, 3> out;
  for (int c = 0; c < 3; ++c)
    out[c] = atlas_position(a.charts[k], cs.rectangles[k], cs.corner_uv[f][c]) +
             Eigen::Vector2d::Constant(0.5);
  return out;
}

void outline_blocks(Canvas& canvas, const chart::ChartSet& cs, const Atlas& a) {
  const std::array<std::uint8_t, 4> dark{40, 40, 40, 255};
  const double t = 1.0 / canvas.scale;  // one picture pixel, in atlas pixels
  for (std::size_t k = 0; k < cs.rectangles.size(); ++k) {
    const auto size = block_size(a.charts[k], cs.rectangles[k]);
    const double x0 = static_cast<double>(a.charts[k].x) + 0.5,
                 y0 = static_cast<double>(a.charts[k].y) + 0.5;
    const double x1 = x0 + static_cast<double>(size[0] - 1);
    const double y1 = y0 + static_cast<double>(size[1] - 1);
    canvas.fill_box(x0, y0, x1, y0 + t, dark);
    canvas.fill_box(x0, y1 - t, x1, y1, dark);
    canvas.fill_box(x0, y0, x0 + t, y1, dark);
    canvas.fill_box(x1 - t, y0, x1, y1, dark);
  }
}

// The mesh boundary along the outlines in orange, and a dark tick at each end of every border
// run (chart_border_table.h): where segments meet at fixed and corner vertices.
void mark_border_runs(Canvas& canvas, const chart::ChartSet& cs, const Atlas& a) {
  const std::array<std::uint8_t, 4> boundary{230, 120, 20, 255}, tick{0, 0, 0, 255};
  const double t = 1.0 / canvas.scale;  // one picture pixel, in atlas pixels
  const chart::BorderTable table = chart::border_table(cs);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const chart::ChartRectangle& r = cs.rectangles[k];
    for (const chart::BorderRun& run : table[k]) {
      const auto at = [&](std::int64_t along) -> Eigen::Vector2d {
        const auto s = chart::side_sample(run.side, along, r);
        return atlas_position(a.charts[k], r,
                              {static_cast<double>(s[0]), static_cast<double>(s[1])}) +
               Eigen::Vector2d::Constant(0.5);
      };
      const Eigen::Vector2d p0 = at(run.begin), p1 = at(run.begin + run.texels);
      if (run.neighbour == kInvalidIndex)
        canvas.fill_box(std::min(p0.x(), p1.x()) - t, std::min(p0.y(), p1.y()) - t,
                        std::max(p0.x(), p1.x()) + t, std::max(p0.y(), p1.y()) + t, boundary);
      // Ticks across the side, 8 picture pixels long.
      const bool along_x = std::abs(p1.x() - p0.x()) >= std::abs(p1.y() - p0.y());
      const double dx = along_x ? t : 4.0 * t, dy = along_x ? 4.0 * t : t;
      for (const Eigen::Vector2d& p : {p0, p1})
        canvas.fill_box(p.x() - dx, p.y() - dy, p.x() + dx, p.y() + dy, tick);
    }
  }
}

// Each chart's id at the centre of its block, as large as fits (up to 3 pixels per font pixel).
void label_charts(Canvas& canvas, const chart::ChartSet& cs, const Atlas& a) {
  for (std::size_t k = 0; k < cs.rectangles.size(); ++k) {
    const std::string id = std::to_string(k);
    const auto size = block_size(a.charts[k], cs.rectangles[k]);
    const std::array<int, 2> unit = render::label_size(id, 1);
    const double room = std::min(static_cast<double>(size[0]) * canvas.scale / unit[0],
                                 static_cast<double>(size[1]) * canvas.scale / unit[1]);
    const int scale = std::min(3, static_cast<int>(room / 2.0));
    if (scale < 1) continue;
    const Eigen::Vector2d c =
        canvas.to_image(static_cast<double>(a.charts[k].x) + 0.5 * static_cast<double>(size[0]),
                        static_cast<double>(a.charts[k].y) + 0.5 * static_cast<double>(size[1]));
    render::draw_label(canvas.image, static_cast<int>(c.x()), static_cast<int>(c.y()), id, scale,
                       {20, 20, 20, 255}, {255, 255, 255, 255});
  }
}

// The mesh from o.views viewpoints side by side.
render::Image render_views(const chart::ChartSet& cs, const render::Shader& shader,
                           const PictureOptions& o) {
  render::RenderOptions ro;
  ro.width = ro.height = o.view_size;
  return render::hconcat(render::render_views(cs.mesh, shader, render::default_views(o.views), ro));
}

// A checker of o.checker_texels-texel cells in each chart's own texel grid, tinted by chart: the
// preview of atlases too large to bake a texture for.
render::Shader texel_checker(const chart::ChartSet& cs, const PictureOptions& o) {
  const double cell = static_cast<double>(o.checker_texels);
  return [&cs, cell, palette = render::distinct_colors(cs.rectangles.size())](
             Face f, const Eigen::Vector3d& b) -> Color {
    const auto& u = cs.corner_uv[f.idx()];
    const Index k = cs.clustering.face_cluster[f.idx()];
    const Eigen::Vector2d t = b.x() * u[0] + b.y() * u[1] + b.z() * u[2];
    const long parity = (static_cast<long>(std::floor(t.x() / cell)) +
                         static_cast<long>(std::floor(t.y() / cell))) &
                        1L;
    const Color tint = palette[k] * 0.35f + Color::Constant(0.65f);
    return parity != 0 ? Color(tint * 0.25f) : tint;
  };
}

}  // namespace

render::Image layout_picture(const chart::ChartSet& cs, const Atlas& atlas,
                             const PictureOptions& o) {
  // One texture per chart is drawn with its textures side by side.
  const Atlas a = side_by_side(atlas);
  Canvas canvas(a, o.max_side);
  const std::vector<Color> palette = render::distinct_colors(cs.rectangles.size());
  for (std::size_t k = 0; k < cs.rectangles.size(); ++k) {
    const Color tint = palette[k] * 0.3f + Color::Constant(0.7f);
    const auto size = block_size(a.charts[k], cs.rectangles[k]);
    canvas.fill_box(static_cast<double>(a.charts[k].x), static_cast<double>(a.charts[k].y),
                    static_cast<double>(a.charts[k].x + size[0]),
                    static_cast<double>(a.charts[k].y + size[1]), render::opaque_srgb8(tint));
  }
  for (std::size_t f = 0; f < cs.corner_uv.size(); ++f)
    canvas.fill_triangle(face_pixels(cs, a, f),
                         render::opaque_srgb8(palette[cs.clustering.face_cluster[f]]));
  outline_blocks(canvas, cs, a);
  mark_border_runs(canvas, cs, a);
  label_charts(canvas, cs, a);
  return canvas.image;
}

render::Image stretch_picture(const chart::ChartSet& cs, const Atlas& atlas,
                              const PictureOptions& o) {
  const Atlas a = side_by_side(atlas);
  Canvas canvas(a, o.max_side);
  const Mesh& mesh = cs.mesh;
  std::vector<double> ratio(mesh.num_faces(), 1.0);
  double surface = 0.0, uv = 0.0;
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    const param::FaceStretch s = param::face_stretch(
        {mesh.position(vs[0]), mesh.position(vs[1]), mesh.position(vs[2])}, cs.corner_uv[f.idx()]);
    ratio[f.idx()] = s.uv_area > 0.0 ? s.surface_area / s.uv_area : 1e9;
    surface += s.surface_area;
    uv += std::max(0.0, s.uv_area);
  }
  const double mean = uv > 0.0 ? surface / uv : 1.0;
  for (Face f : mesh.faces()) {
    const float x =
        static_cast<float>(std::clamp(std::log2(ratio[f.idx()] / mean) / 2.0, -1.0, 1.0));
    // White at 1; as the paper's Fig. 7, blue (x > 0: a texel covers more surface than average,
    // under-sampled) or red (x < 0, over-sampled) as |x| grows.
    const Color c = x > 0.0f ? Color(1.0f - x, 1.0f - x, 1.0f) : Color(1.0f, 1.0f + x, 1.0f + x);
    canvas.fill_triangle(face_pixels(cs, a, f.idx()), render::opaque_srgb8(c));
  }
  outline_blocks(canvas, cs, a);
  return canvas.image;
}

render::Image preview_picture(const chart::ChartSet& cs, const Atlas& a,
                              const render::Image& texture, const PictureOptions& o) {
  if (a.textures.size() > 1)
    throw UsageError(fmt::format("preview: the atlas has {} textures, not one", a.textures.size()));
  if (texture.width != a.width || texture.height != a.height)
    throw UsageError(fmt::format("preview: the texture is {}x{}, the atlas {}x{}", texture.width,
                                 texture.height, a.width, a.height));
  if (const std::string problem = check_atlas(cs.rectangles, a); !problem.empty())
    throw UsageError("preview: the atlas is not of these charts: " + problem);
  const std::vector<std::array<Eigen::Vector2d, 3>> uv = atlas_uv(cs, a);
  const render::Shader shader = [&](Face f, const Eigen::Vector3d& b) -> Color {
    const auto& u = uv[f.idx()];
    return sample_bilinear(texture, b.x() * u[0] + b.y() * u[1] + b.z() * u[2]);
  };
  return render_views(cs, shader, o);
}

render::Image atlas_field_picture(const chart::ChartSet& cs, const Atlas& a,
                                  const std::function<Color(const Eigen::Vector2d&)>& colour,
                                  const PictureOptions& o) {
  if (a.textures.size() > 1)
    throw UsageError(
        fmt::format("field picture: the atlas has {} textures, not one", a.textures.size()));
  if (const std::string problem = check_atlas(cs.rectangles, a); !problem.empty())
    throw UsageError("field picture: the atlas is not of these charts: " + problem);
  const std::vector<std::array<Eigen::Vector2d, 3>> uv = atlas_uv(cs, a);
  const render::Shader shader = [&](Face f, const Eigen::Vector3d& b) -> Color {
    const auto& u = uv[f.idx()];
    return colour(b.x() * u[0] + b.y() * u[1] + b.z() * u[2]);
  };
  return render_views(cs, shader, o);
}

render::Image preview_picture(const chart::ChartSet& cs, const Atlas& a, const PictureOptions& o) {
  if (o.checker_texels < 1) throw UsageError("preview: checker_texels must be >= 1");
  // One texture per chart is drawn as the pictures draw it: its textures side by side.
  const Atlas single = side_by_side(a);
  if (static_cast<double>(single.width) * static_cast<double>(single.height) > o.max_baked_pixels ||
      std::max(single.width, single.height) > kMaxTextureSide)
    return render_views(cs, texel_checker(cs, o), o);
  TextureOptions to;
  to.checker_texels = o.checker_texels;
  GeometryImageOptions positions_only;
  positions_only.normals = false;
  const render::Image texture =
      bake_checker_texture(cs, single, sample_geometry(cs, single, positions_only), to);
  return preview_picture(cs, single, texture, o);
}

}  // namespace rectatlas::atlas
