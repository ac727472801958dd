// Orthographic z-buffer rasterizer with deferred shading.
//
// The frame is drawn in bands of rows. Pass 1 scan-converts every face that reaches a band into
// its supersampled buffer of (depth, face) with integer edge functions on 8-bit sub-sample
// fixed-point coordinates and a top-left fill rule, so faces sharing an edge cover each sample
// exactly once (no cracks, no double hits) and the result does not depend on rounding. Pass 2
// walks the band's output pixels and shades each face seen in a pixel once, at the centroid of
// its samples there (barycentrics from the same fixed-point coordinates; under an orthographic
// camera they equal the 3D barycentrics), and averages the s × s samples (weighted by those
// counts, background included) in linear RGB before the sRGB encoding.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/render/render.h>

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/parallel.h>

namespace rectatlas::render {
namespace {

constexpr int kSubBits = 8;  // fixed-point bits per sample
constexpr std::int64_t kSubOne = std::int64_t{1} << kSubBits;
constexpr std::int64_t kSubHalf = kSubOne / 2;

void check_options(const RenderOptions& o) {
  auto in = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
  if (o.width < 1 || o.width > 16384 || o.height < 1 || o.height > 16384)
    throw UsageError(fmt::format("render: image size {}x{} outside 1..16384", o.width, o.height));
  if (o.supersample < 1 || o.supersample > 8)
    throw UsageError(fmt::format("render: supersample {} outside 1..8", o.supersample));
  if (!in(o.margin, 0.0, 100.0))
    throw UsageError(fmt::format("render: margin {} outside 0..100", o.margin));
  if (!in(o.ambient, 0.0, 1.0))
    throw UsageError(fmt::format("render: ambient {} outside 0..1", o.ambient));
  if (o.outline_faces && (!in(o.outline_width, 0.0, 1000.0) || !in(o.outline_darkness, 0.0, 1.0)))
    throw UsageError(fmt::format("render: outline width {} or darkness {} out of range",
                                 o.outline_width, o.outline_darkness));
}

// Camera frame: right, up, forward (= view direction), all unit and orthogonal.
struct Frame {
  Eigen::Vector3d right, up, forward;
};

Frame make_frame(const View& view) {
  const double len = view.direction.norm();
  if (!std::isfinite(len) || len <= 0.0)
    throw UsageError("render: the view direction is zero or not finite");
  Frame fr;
  fr.forward = view.direction / len;
  Eigen::Vector3d up = view.up.allFinite() ? view.up : Eigen::Vector3d::Zero();
  Eigen::Vector3d right = fr.forward.cross(up);
  if (right.norm() <= 1e-9 * std::max(1.0, up.norm())) {
    // up is zero or parallel to the direction: take the world axis least aligned with it.
    Eigen::Index axis = 0;
    fr.forward.cwiseAbs().minCoeff(&axis);
    right = fr.forward.cross(Eigen::Vector3d::Unit(axis));
  }
  fr.right = right.normalized();
  fr.up = fr.right.cross(fr.forward);
  return fr;
}

// Edge function of the directed edge a→b at p (twice the signed area of a, b, p); for a triangle
// abc, area2 = edge(a, b, c) and inside points have all three edge values of area2's sign.
inline std::int64_t edge(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by,
                         std::int64_t px, std::int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Fill rule for samples exactly on an edge: of the two triangles that share an edge (same screen
// orientation, so they run along it in opposite directions) exactly one owns such samples.
inline bool owns_boundary(std::int64_t dx, std::int64_t dy) {
  return dy > 0 || (dy == 0 && dx < 0);
}

// The first and last sample index at or after / at or before fixed-point coordinate v.
inline std::int64_t first_sample(std::int64_t v) {
  return (v - kSubHalf + kSubOne - 1) >> kSubBits;
}
inline std::int64_t last_sample(std::int64_t v) { return (v - kSubHalf) >> kSubBits; }

// Sample rows row0 .. row0 + h - 1 of the supersampled frame (a band of it).
struct Buffers {
  int w = 0, h = 0;  // in samples
  int row0 = 0;
  std::vector<float> depth;  // larger = farther
  std::vector<Index> face;   // kInvalidIndex where nothing was drawn
};

void rasterize_face(Buffers& buf, Index f, std::array<std::int64_t, 3> x,
                    std::array<std::int64_t, 3> y, std::array<float, 3> z) {
  std::int64_t area2 = edge(x[0], y[0], x[1], y[1], x[2], y[2]);
  if (area2 == 0) return;  // edge-on or degenerate: covers no sample
  if (area2 < 0) {         // two-sided: bring every face to the same screen orientation
    std::swap(x[1], x[2]);
    std::swap(y[1], y[2]);
    std::swap(z[1], z[2]);
    area2 = -area2;
  }
  // Sample (i, j) sits at fixed-point (i * kSubOne + kSubHalf, j * kSubOne + kSubHalf).
  const std::int64_t min_x = std::min({x[0], x[1], x[2]}), max_x = std::max({x[0], x[1], x[2]});
  const std::int64_t min_y = std::min({y[0], y[1], y[2]}), max_y = std::max({y[0], y[1], y[2]});
  const std::int64_t i0 = std::max<std::int64_t>(0, first_sample(min_x));
  const std::int64_t i1 = std::min<std::int64_t>(buf.w - 1, last_sample(max_x));
  const std::int64_t j0 = std::max<std::int64_t>(buf.row0, first_sample(min_y));
  const std::int64_t j1 = std::min<std::int64_t>(buf.row0 + buf.h - 1, last_sample(max_y));
  if (i0 > i1 || j0 > j1) return;

  // Edge k is opposite vertex k: e0 = (1→2), e1 = (2→0), e2 = (0→1). e_k / area2 is the weight of
  // vertex k. A sample is inside when every e_k > 0, or e_k == 0 on an owned edge (bias -1 turns
  // "> 0" into ">= 0").
  const std::array<int, 3> from = {1, 2, 0}, to = {2, 0, 1};
  std::array<std::int64_t, 3> row{}, step_x{}, step_y{}, bias{};
  const std::int64_t px = i0 * kSubOne + kSubHalf, py = j0 * kSubOne + kSubHalf;
  for (int k = 0; k < 3; ++k) {
    const int a = from[static_cast<std::size_t>(k)], b = to[static_cast<std::size_t>(k)];
    const std::int64_t ax = x[static_cast<std::size_t>(a)], ay = y[static_cast<std::size_t>(a)];
    const std::int64_t bx = x[static_cast<std::size_t>(b)], by = y[static_cast<std::size_t>(b)];
    row[static_cast<std::size_t>(k)] = edge(ax, ay, bx, by, px, py);
    step_x[static_cast<std::size_t>(k)] = -(by - ay) * kSubOne;
    step_y[static_cast<std::size_t>(k)] = (bx - ax) * kSubOne;
    bias[static_cast<std::size_t>(k)] = owns_boundary(bx - ax, by - ay) ? 0 : -1;
  }
  // Depth as a plane in the edge values: z = z0 + (e1 (z1 - z0) + e2 (z2 - z0)) / area2.
  const double inv_area = 1.0 / static_cast<double>(area2);
  const double dz1 = (z[1] - z[0]) * inv_area, dz2 = (z[2] - z[0]) * inv_area;

  const std::array<Eigen::Vector2d, 3> corners = {
      Eigen::Vector2d(static_cast<double>(x[0]), static_cast<double>(y[0])),
      Eigen::Vector2d(static_cast<double>(x[1]), static_cast<double>(y[1])),
      Eigen::Vector2d(static_cast<double>(x[2]), static_cast<double>(y[2]))};
  for (std::int64_t j = j0; j <= j1; ++j) {
    // Only the samples of the row near the triangle (a sliver's bounding box may be the frame);
    // the edge functions decide exactly, the span only skips samples a sample away or more.
    const auto [lo, hi] =
        detail::triangle_row_span(corners, static_cast<double>(j * kSubOne + kSubHalf));
    const std::int64_t first =
        std::max(i0, first_sample(static_cast<std::int64_t>(std::floor(lo)) - kSubOne));
    const std::int64_t last =
        std::min(i1, last_sample(static_cast<std::int64_t>(std::ceil(hi)) + kSubOne));
    const std::int64_t skip = std::max<std::int64_t>(0, first - i0);
    std::int64_t e0 = row[0] + bias[0] + skip * step_x[0];
    std::int64_t e1 = row[1] + bias[1] + skip * step_x[1];
    std::int64_t e2 = row[2] + bias[2] + skip * step_x[2];
    const std::size_t base =
        static_cast<std::size_t>(j - buf.row0) * static_cast<std::size_t>(buf.w);
    for (std::int64_t i = i0 + skip; i <= last; ++i) {
      if ((e0 | e1 | e2) >= 0) {
        const double w1 = static_cast<double>(e1 - bias[1]), w2 = static_cast<double>(e2 - bias[2]);
        const float depth = static_cast<float>(z[0] + w1 * dz1 + w2 * dz2);
        const std::size_t s = base + static_cast<std::size_t>(i);
        if (depth < buf.depth[s]) {
          buf.depth[s] = depth;
          buf.face[s] = f;
        }
      }
      e0 += step_x[0];
      e1 += step_x[1];
      e2 += step_x[2];
    }
    for (int k = 0; k < 3; ++k)
      row[static_cast<std::size_t>(k)] += step_y[static_cast<std::size_t>(k)];
  }
}

// What every view of one mesh shares, found once for all the views render_views() draws: the
// vertices its faces use (only those are framed and projected), the sphere that frames them, and
// the normals before a view turns them towards its camera.
struct Framing {
  std::vector<char> used;
  Eigen::Vector3d centre;
  double radius = 1.0;
  std::vector<Eigen::Vector3d> face_normals;
  std::vector<Eigen::Vector3f> vertex_normals;  // empty without smooth shading
};

// The bounding sphere of the face vertices is centred on their box (mesh::bounding_box) and
// reaches the farthest of them. \pre the mesh has faces.
Framing frame_mesh(const Mesh& mesh, bool smooth_shading) {
  Framing out;
  out.used.assign(mesh.num_vertices(), 0);
  for (Face f : mesh.faces())
    for (Vertex v : mesh.vertices(f)) out.used[v.idx()] = 1;
  const mesh::BoundingBox box = mesh::bounding_box(mesh);
  // Halved before the sum and the norm taken stably, so that coordinates near 1e300 do not
  // overflow.
  out.centre = 0.5 * box.min + 0.5 * box.max;
  double radius = 0.0;
  for (Vertex v : mesh.vertices()) {
    if (!out.used[v.idx()]) continue;
    const Eigen::Vector3d& p = mesh.position(v);
    if (!p.allFinite())
      throw UsageError(fmt::format("render: vertex {} has a non-finite position", v.idx()));
    radius = std::max(radius, (p - out.centre).stableNorm());
  }
  if (!std::isfinite(radius)) throw UsageError("render: the mesh's extent overflows a double");
  if (radius > 0.0) out.radius = radius;
  out.face_normals.resize(mesh.num_faces());
  for (Face f : mesh.faces()) out.face_normals[f.idx()] = mesh::face_normal(mesh, f);
  if (smooth_shading) {
    const std::vector<Eigen::Vector3d> vn = mesh::vertex_normals(mesh);
    out.vertex_normals.resize(vn.size());
    for (std::size_t i = 0; i < vn.size(); ++i) out.vertex_normals[i] = vn[i].cast<float>();
  }
  return out;
}

// The vertices in fixed-point sample coordinates (y down) and normalized depth.
struct Projected {
  std::vector<std::int64_t> x, y;
  std::vector<float> z;
};

Projected project(const Mesh& mesh, const Framing& framing, const Frame& frame, int frame_w,
                  int frame_h, double margin) {
  const double scale = 0.5 * std::min(frame_w, frame_h) / (framing.radius * (1.0 + margin));
  const std::size_t nv = mesh.num_vertices();
  Projected out{std::vector<std::int64_t>(nv), std::vector<std::int64_t>(nv),
                std::vector<float>(nv)};
  for (Vertex v : mesh.vertices()) {
    if (!framing.used[v.idx()]) continue;
    const Eigen::Vector3d d = mesh.position(v) - framing.centre;
    const double x = 0.5 * frame_w + scale * d.dot(frame.right);
    const double y = 0.5 * frame_h - scale * d.dot(frame.up);
    out.x[v.idx()] = static_cast<std::int64_t>(std::llround(x * static_cast<double>(kSubOne)));
    out.y[v.idx()] = static_cast<std::int64_t>(std::llround(y * static_cast<double>(kSubOne)));
    out.z[v.idx()] = static_cast<float>(d.dot(frame.forward) / framing.radius);
  }
  return out;
}

// The faces that reach each band of sample rows, in face order: band b's are
// faces[start[b]] .. faces[start[b + 1] - 1].
struct Bands {
  std::size_t count = 0;
  std::vector<std::size_t> start;
  std::vector<Index> faces;
};

Bands bin_faces(const Mesh& mesh, const Projected& at, int frame_h, int band_rows) {
  Bands bands;
  bands.count = static_cast<std::size_t>((frame_h + band_rows - 1) / band_rows);
  const auto face_bands = [&](Face f) {
    const auto v = mesh.vertices(f);
    const std::int64_t lo = std::max<std::int64_t>(
        0, first_sample(std::min({at.y[v[0].idx()], at.y[v[1].idx()], at.y[v[2].idx()]})));
    const std::int64_t hi = std::min<std::int64_t>(
        frame_h - 1, last_sample(std::max({at.y[v[0].idx()], at.y[v[1].idx()], at.y[v[2].idx()]})));
    return lo > hi ? std::pair<std::size_t, std::size_t>(1, 0)
                   : std::pair<std::size_t, std::size_t>(static_cast<std::size_t>(lo / band_rows),
                                                         static_cast<std::size_t>(hi / band_rows));
  };
  bands.start.assign(bands.count + 1, 0);
  for (Face f : mesh.faces()) {
    const auto [b0, b1] = face_bands(f);
    for (std::size_t b = b0; b <= b1; ++b) ++bands.start[b + 1];
  }
  for (std::size_t b = 0; b < bands.count; ++b) bands.start[b + 1] += bands.start[b];
  bands.faces.resize(bands.start[bands.count]);
  std::vector<std::size_t> fill(bands.start.begin(), bands.start.end() - 1);
  for (Face f : mesh.faces()) {
    const auto [b0, b1] = face_bands(f);
    for (std::size_t b = b0; b <= b1; ++b) bands.faces[fill[b]++] = f.idx();
  }
  return bands;
}

// Lighting: headlight along the view direction, two-sided (the normal is turned to face the
// camera using the face normal's side), and the shader's albedo.
class Shading {
 public:
  Shading(const Mesh& mesh, const Shader& shader, const Frame& frame, const Framing& framing,
          const Projected& at, const RenderOptions& options)
      : mesh_(mesh),
        shader_(shader),
        at_(at),
        smooth_(options.smooth_shading),
        outline_(options.outline_faces),
        face_normals_(mesh.num_faces()),
        face_side_(mesh.num_faces(), 1.0F),
        vertex_normals_(framing.vertex_normals),
        to_light_((-frame.forward).cast<float>()),
        ambient_(static_cast<float>(options.ambient)),
        outline_half_(static_cast<float>(0.5 * options.outline_width * options.supersample)),
        outline_keep_(static_cast<float>(1.0 - options.outline_darkness)) {
    for (Face f : mesh.faces()) {
      Eigen::Vector3d n = framing.face_normals[f.idx()];
      if (n.dot(frame.forward) > 0.0) {
        n = -n;
        face_side_[f.idx()] = -1.0F;
      }
      face_normals_[f.idx()] = n.cast<float>();
    }
  }

  //! The colour of face f at (px, py), a point in fixed-point sample coordinates inside it.
  Eigen::Vector3f operator()(Face f, double px, double py) const {
    const auto v = mesh_.vertices(f);
    const std::int64_t x0 = at_.x[v[0].idx()], y0 = at_.y[v[0].idx()];
    const std::int64_t x1 = at_.x[v[1].idx()], y1 = at_.y[v[1].idx()];
    const std::int64_t x2 = at_.x[v[2].idx()], y2 = at_.y[v[2].idx()];
    const double area2 = static_cast<double>(edge(x0, y0, x1, y1, x2, y2));
    auto edge_at = [&](std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by) {
      return static_cast<double>(bx - ax) * (py - static_cast<double>(ay)) -
             static_cast<double>(by - ay) * (px - static_cast<double>(ax));
    };
    Eigen::Vector3d bary(edge_at(x1, y1, x2, y2) / area2, edge_at(x2, y2, x0, y0) / area2, 0.0);
    bary = bary.cwiseMax(0.0).cwiseMin(1.0);  // inside by construction: only guards rounding
    bary.z() = std::max(0.0, 1.0 - bary.x() - bary.y());

    float light = ambient_ + (1.0F - ambient_) * lambert(f, bary);
    if (outline_) {
      // Screen distance (in samples) to the nearest edge: weight × height over that edge.
      const double ex[3] = {static_cast<double>(x2 - x1), static_cast<double>(x0 - x2),
                            static_cast<double>(x1 - x0)};
      const double ey[3] = {static_cast<double>(y2 - y1), static_cast<double>(y0 - y2),
                            static_cast<double>(y1 - y0)};
      double dist = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const double len = std::hypot(ex[k], ey[k]);
        if (len > 0.0) dist = std::min(dist, bary[k] * std::abs(area2) / len);
      }
      if (dist / static_cast<double>(kSubOne) < outline_half_) light *= outline_keep_;
    }
    const Eigen::Vector3f albedo = shader_(f, bary);
    Eigen::Vector3f c = albedo * light;
    for (int k = 0; k < 3; ++k)
      if (!(c[k] >= 0.0F)) c[k] = 0.0F;  // also maps NaN to 0
    return c.cwiseMin(1.0F);
  }

 private:
  float lambert(Face f, const Eigen::Vector3d& bary) const {
    const Eigen::Vector3f& nf_dir = face_normals_[f.idx()];
    if (!smooth_) return std::max(0.0F, nf_dir.dot(to_light_));
    // Interpolated, and turned to the camera as its face's normal was.
    const auto v = mesh_.vertices(f);
    const Eigen::Vector3f n =
        face_side_[f.idx()] * (static_cast<float>(bary.x()) * vertex_normals_[v[0].idx()] +
                               static_cast<float>(bary.y()) * vertex_normals_[v[1].idx()] +
                               static_cast<float>(bary.z()) * vertex_normals_[v[2].idx()]);
    const float len = n.norm();
    return len > 0.0F ? std::max(0.0F, n.dot(to_light_) / len) : nf_dir.dot(to_light_);
  }

  const Mesh& mesh_;
  const Shader& shader_;
  const Projected& at_;
  bool smooth_, outline_;
  std::vector<Eigen::Vector3f> face_normals_;
  std::vector<float> face_side_;  // -1 where the face's own normal points away
  const std::vector<Eigen::Vector3f>& vertex_normals_;
  Eigen::Vector3f to_light_;
  float ambient_, outline_half_, outline_keep_;
};

// Pass 1 on band b: its faces' samples into the band's buffers.
void draw_band(Buffers& buf, const Mesh& mesh, const Projected& at, const Bands& bands,
               std::size_t b) {
  const std::size_t used = static_cast<std::size_t>(buf.w) * static_cast<std::size_t>(buf.h);
  std::fill_n(buf.depth.begin(), used, std::numeric_limits<float>::infinity());
  std::fill_n(buf.face.begin(), used, kInvalidIndex);
  for (std::size_t i = bands.start[b]; i < bands.start[b + 1]; ++i) {
    const auto v = mesh.vertices(Face(bands.faces[i]));
    rasterize_face(buf, bands.faces[i], {at.x[v[0].idx()], at.x[v[1].idx()], at.x[v[2].idx()]},
                   {at.y[v[0].idx()], at.y[v[1].idx()], at.y[v[2].idx()]},
                   {at.z[v[0].idx()], at.z[v[1].idx()], at.z[v[2].idx()]});
  }
}

// A face seen in an output pixel: its samples there, and their sum in sample indices.
struct Hit {
  Index face;
  int count;
  std::int64_t sum_x, sum_y;
};

// Pass 2 on the band in `buf`: its output pixels that see a face. Multisampling: the coverage
// and depth test run per sample, but each face seen in a pixel is shaded once, at the centroid
// of its samples there (inside the face: a convex combination of inside points), and weighted by
// their count. Most pixels see one face, so the shader runs about once per pixel instead of ss²
// times.
void shade_band(const Buffers& buf, int ss, const Shading& shade, const Eigen::Vector3f& bg,
                std::vector<Hit>& hits, Image& image) {
  const float inv_count = 1.0F / static_cast<float>(ss * ss);
  for (int y = buf.row0 / ss; y < (buf.row0 + buf.h) / ss; ++y) {
    for (int x = 0; x < image.width; ++x) {
      hits.clear();
      int background = 0;
      for (int dj = 0; dj < ss; ++dj) {
        const int sj = y * ss + dj;
        for (int di = 0; di < ss; ++di) {
          const int si = x * ss + di;
          const Index f =
              buf.face[static_cast<std::size_t>(sj - buf.row0) * static_cast<std::size_t>(buf.w) +
                       static_cast<std::size_t>(si)];
          if (f == kInvalidIndex) {
            ++background;
            continue;
          }
          auto it =
              std::find_if(hits.begin(), hits.end(), [f](const Hit& h) { return h.face == f; });
          if (it == hits.end()) it = hits.insert(hits.end(), Hit{f, 0, 0, 0});
          ++it->count;
          it->sum_x += si;
          it->sum_y += sj;
        }
      }
      if (hits.empty()) continue;  // already the background
      Eigen::Vector3f sum = static_cast<float>(background) * bg;
      for (const Hit& h : hits) {
        const double n = static_cast<double>(h.count);
        const double px = (static_cast<double>(h.sum_x) / n) * static_cast<double>(kSubOne) +
                          static_cast<double>(kSubHalf);
        const double py = (static_cast<double>(h.sum_y) / n) * static_cast<double>(kSubOne) +
                          static_cast<double>(kSubHalf);
        sum += static_cast<float>(h.count) * shade(Face(h.face), px, py);
      }
      sum *= inv_count;
      std::uint8_t* p = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) p[c] = linear_to_srgb8(sum[c]);
    }
  }
}

Image background(const RenderOptions& options) {
  const auto& bg8 = options.background;
  return Image(options.width, options.height, {bg8[0], bg8[1], bg8[2], 255});
}

// One view of a framed mesh. \pre the options are checked, the mesh has faces.
Image draw(const Mesh& mesh, const Shader& shader, const Frame& frame, const Framing& framing,
           const RenderOptions& options) {
  const int ss = options.supersample;
  const auto& bg8 = options.background;
  Image image = background(options);
  Buffers buf;
  buf.w = options.width * ss;
  const int frame_h = options.height * ss;
  const Projected at = project(mesh, framing, frame, buf.w, frame_h, options.margin);

  // The frame is drawn in bands of kBandPixels pixel rows whose buffers stay in cache and are
  // reused, instead of one W·H·ss² buffer per view (13 MB at 640² and 2 × 2 samples, most of
  // whose cost was its first touch). Each band draws the faces that reach its rows in face
  // order, so depth ties resolve as in one pass over the whole frame.
  constexpr int kBandPixels = 16;
  const int band_rows = kBandPixels * ss;
  const Bands bands = bin_faces(mesh, at, frame_h, band_rows);
  buf.depth.resize(static_cast<std::size_t>(buf.w) * static_cast<std::size_t>(band_rows));
  buf.face.resize(buf.depth.size());

  const Shading shading(mesh, shader, frame, framing, at, options);
  const Eigen::Vector3f bg(srgb8_to_linear(bg8[0]), srgb8_to_linear(bg8[1]),
                           srgb8_to_linear(bg8[2]));
  std::vector<Hit> hits;
  hits.reserve(static_cast<std::size_t>(ss) * static_cast<std::size_t>(ss));
  for (std::size_t b = 0; b < bands.count; ++b) {
    buf.row0 = static_cast<int>(b) * band_rows;
    buf.h = std::min(band_rows, frame_h - buf.row0);
    draw_band(buf, mesh, at, bands, b);
    shade_band(buf, ss, shading, bg, hits, image);
  }
  return image;
}

}  // namespace

Image render(const Mesh& mesh, const Shader& shader, const View& view,
             const RenderOptions& options) {
  check_options(options);
  if (!shader) throw UsageError("render: empty shader");
  const Frame frame = make_frame(view);
  if (mesh.empty()) return background(options);
  return draw(mesh, shader, frame, frame_mesh(mesh, options.smooth_shading), options);
}

std::vector<Image> render_views(const Mesh& mesh, const Shader& shader, std::span<const View> views,
                                const RenderOptions& options) {
  check_options(options);
  if (!shader) throw UsageError("render: empty shader");
  std::vector<Frame> frames;
  frames.reserve(views.size());
  for (const View& v : views) frames.push_back(make_frame(v));
  std::vector<Image> images(views.size());
  if (mesh.empty()) {
    for (Image& im : images) im = background(options);
    return images;
  }
  const Framing framing = frame_mesh(mesh, options.smooth_shading);
  mesh::parallel_for(views.size(), 1, [&](std::size_t i) {
    images[i] = draw(mesh, shader, frames[i], framing, options);
  });
  return images;
}

Image render_face_colors(const Mesh& mesh, std::span<const Eigen::Vector3f> face_colors,
                         const View& view, const RenderOptions& options) {
  if (face_colors.size() != mesh.num_faces())
    throw UsageError(fmt::format("render_face_colors: {} colours for {} faces", face_colors.size(),
                                 mesh.num_faces()));
  const Shader shader = [face_colors](Face f, const Eigen::Vector3d&) {
    return face_colors[f.idx()];
  };
  return render(mesh, shader, view, options);
}

}  // namespace rectatlas::render
