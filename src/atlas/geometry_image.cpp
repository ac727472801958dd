// Geometry-image sampling. Border samples are computed per segment, once, and copied into every
// chart that walks the segment, so shared samples are bit-identical; interior samples come from
// rasterizing each face's UV triangle over the integer samples strictly inside its rectangle.

#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/chart/embed.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/stopwatch.h>

#include <fmt/format.h>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/parallel.h>

namespace rectatlas::atlas {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Sample {
  Vector3d position = Vector3d::Zero();
  Vector3d normal = Vector3d::Zero();
  SurfacePoint where;
};

// The point of face f at weight 1 − l on vertex a and l on vertex b (both vertices of f).
SurfacePoint on_edge(const Mesh& mesh, Face f, Vertex a, Vertex b, double l) {
  std::array<double, 3> w{0.0, 0.0, 0.0};
  w[static_cast<std::size_t>(mesh.corner_index(f, a))] = 1.0 - l;
  w[static_cast<std::size_t>(mesh.corner_index(f, b))] = l;
  return {f.idx(), w};
}

Vector3d unit_or_zero(const Vector3d& n) {
  const double len = n.norm();
  return len > 0.0 && std::isfinite(len) ? Vector3d(n / len) : Vector3d::Zero();
}

Vector2d corner_uv(const chart::ChartSet& cs, Face f, Vertex v) {
  return cs.corner_uv[f.idx()][static_cast<std::size_t>(cs.mesh.corner_index(f, v))];
}

// The samples of segment `si` at texel offsets 0 .. texels from its start, from the side its
// halfedges are stored for: the vertex offsets are the UV distances from the start along the
// (straight) rectangle side, and a sample between two vertices interpolates their edge linearly.
std::vector<Sample> segment_samples(const chart::ChartSet& cs, const std::vector<Vector3d>& vn,
                                    Index si) {
  const Mesh& mesh = cs.mesh;
  const chart::Segment& s = cs.borders.segments[si];
  const std::size_t n = s.halfedges.size();
  const std::int64_t texels = s.texels;
  const chart::ChartRectangle& r = cs.rectangles[s.chart];
  const double tol = 1e-6 * static_cast<double>(std::max<std::int64_t>({r.width, r.height, 1}));

  std::vector<Vertex> vertex(n + 1);
  std::vector<Vector2d> uv(n + 1);
  for (std::size_t j = 0; j < n; ++j) {
    const Halfedge he = s.halfedges[j];
    const Face f = mesh.face(he);
    vertex[j] = mesh.from_vertex(he);
    vertex[j + 1] = mesh.to_vertex(he);
    uv[j] = corner_uv(cs, f, vertex[j]);
    if (j + 1 == n) uv[n] = corner_uv(cs, f, vertex[n]);
  }
  const Vector2d along = uv[n] - uv[0];
  const double length = along.norm();
  if (n == 0 || std::abs(length - static_cast<double>(texels)) > tol)
    throw MethodError(fmt::format(
        "geometry image: segment {} spans {:.9g} texels in chart {}, but its length is {}", si,
        length, s.chart, texels));
  const Vector2d dir = along / length;
  std::vector<double> offset(n + 1);
  for (std::size_t j = 0; j <= n; ++j)
    offset[j] = std::clamp((uv[j] - uv[0]).dot(dir), 0.0, static_cast<double>(texels));
  offset[0] = 0.0;
  offset[n] = static_cast<double>(texels);
  for (std::size_t j = 1; j <= n; ++j) offset[j] = std::max(offset[j], offset[j - 1]);

  // A sample this close to a vertex's offset is that vertex (its exact position and normal).
  constexpr double kSnap = 1e-9;
  const bool normals = !vn.empty();
  std::vector<Sample> out(static_cast<std::size_t>(texels) + 1);
  std::size_t j = 0;
  for (std::int64_t t = 0; t <= texels; ++t) {
    const double x = static_cast<double>(t);
    while (j + 1 < n && offset[j + 1] < x) ++j;
    Sample& o = out[static_cast<std::size_t>(t)];
    const Vertex a = vertex[j], b = vertex[j + 1];
    const Face f = mesh.face(s.halfedges[j]);
    if (std::abs(x - offset[j]) <= kSnap) {
      o = {mesh.position(a), normals ? vn[a.idx()] : Vector3d::Zero(), on_edge(mesh, f, a, b, 0.0)};
    } else if (std::abs(offset[j + 1] - x) <= kSnap) {
      o = {mesh.position(b), normals ? vn[b.idx()] : Vector3d::Zero(), on_edge(mesh, f, a, b, 1.0)};
    } else {
      const double span = offset[j + 1] - offset[j];
      const double l = span > 0.0 ? std::clamp((x - offset[j]) / span, 0.0, 1.0) : 0.0;
      o.position = (1.0 - l) * mesh.position(a) + l * mesh.position(b);
      if (normals) o.normal = unit_or_zero((1.0 - l) * vn[a.idx()] + l * vn[b.idx()]);
      o.where = on_edge(mesh, f, a, b, l);
    }
  }
  return out;
}

// The barycentric weights of the point of triangle u nearest to p (p itself when inside).
Vector3d nearest_barycentric(const std::array<Vector2d, 3>& u, const Vector2d& p) {
  const double area2 = mesh::orient2(u[0], u[1], u[2]);
  Vector3d l(mesh::orient2(u[1], u[2], p) / area2, mesh::orient2(u[2], u[0], p) / area2, 0.0);
  l.z() = 1.0 - l.x() - l.y();
  if (l.minCoeff() >= 0.0) return l;
  Vector3d best = Vector3d::Zero();
  double best_d = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const int a = e, b = (e + 1) % 3;
    const Vector2d d = u[b] - u[a];
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp((p - u[a]).dot(d) / dd, 0.0, 1.0) : 0.0;
    const double dist = (u[a] + t * d - p).squaredNorm();
    if (dist < best_d) {
      best_d = dist;
      best = Vector3d::Zero();
      best[a] = 1.0 - t;
      best[b] = t;
    }
  }
  return best;
}

double distance_to_triangle(const std::array<Vector2d, 3>& u, const Vector2d& p) {
  const Vector3d l = nearest_barycentric(u, p);
  return (l.x() * u[0] + l.y() * u[1] + l.z() * u[2] - p).norm();
}

struct ChartSampler {
  const chart::ChartSet& cs;
  const Atlas& atlas;
  const std::vector<Vector3d>& vn;
  const std::vector<std::vector<Sample>>& segment;
  GeometryImage& out;

  std::size_t slot(Index k, std::int64_t i, std::int64_t j) const {
    const auto [x, y] = atlas_pixel(atlas.charts[k], cs.rectangles[k], i, j);
    return out.index(x, y);
  }

  void put(std::size_t at, const Sample& s) const {
    out.positions[at] = s.position;
    if (!out.normals.empty()) out.normals[at] = s.normal;
    if (!out.locations.empty()) out.locations[at] = s.where;
    out.mask[at] = 1;
  }

  Sample interpolate(Face f, const Vector3d& l) const {
    const auto v = cs.mesh.vertices(f);
    Vector3d w = l.cwiseMax(0.0);
    w /= w.sum();
    Sample s;
    s.position = w.x() * cs.mesh.position(v[0]) + w.y() * cs.mesh.position(v[1]) +
                 w.z() * cs.mesh.position(v[2]);
    if (!vn.empty())
      s.normal =
          unit_or_zero(w.x() * vn[v[0].idx()] + w.y() * vn[v[1].idx()] + w.z() * vn[v[2].idx()]);
    s.where = {f.idx(), {w.x(), w.y(), w.z()}};
    return s;
  }

  // Samples strictly inside the rectangle, each from the face that holds it best (largest
  // smallest barycentric weight: a sample on an edge or vertex goes to one of its faces,
  // whichever comes first in the chart's face list).
  std::size_t interior(Index k) const {
    const chart::ChartRectangle& r = cs.rectangles[k];
    const std::int64_t w = r.width, h = r.height;
    if (w < 2 || h < 2) return 0;
    const std::size_t nx = static_cast<std::size_t>(w - 1), ny = static_cast<std::size_t>(h - 1);
    std::vector<double> best(nx * ny, -std::numeric_limits<double>::infinity());
    std::vector<Index> face(nx * ny, kInvalidIndex);
    const double eps = 1e-9 * static_cast<double>(std::max(w, h));
    const std::vector<Face>& faces = cs.clustering.clusters[k].faces;
    for (Face f : faces) {
      const auto& u = cs.corner_uv[f.idx()];
      const double area2 = mesh::orient2(u[0], u[1], u[2]);
      if (!(area2 > 0.0)) continue;
      const auto range = [&](double lo, double hi, std::int64_t max) {
        return std::pair<std::int64_t, std::int64_t>(
            std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(lo - eps))),
            std::min<std::int64_t>(max - 1, static_cast<std::int64_t>(std::floor(hi + eps))));
      };
      const auto [i0, i1] = range(std::min({u[0].x(), u[1].x(), u[2].x()}),
                                  std::max({u[0].x(), u[1].x(), u[2].x()}), w);
      const auto [j0, j1] = range(std::min({u[0].y(), u[1].y(), u[2].y()}),
                                  std::max({u[0].y(), u[1].y(), u[2].y()}), h);
      // The weights of vertices 0 and 1 as planes c + x·(i) + y·(j): the scan only ranks the
      // faces, so the weights of the face that wins are computed again exactly below.
      const double inv = 1.0 / area2;
      const auto plane = [inv](const Vector2d& a, const Vector2d& b) {
        const Vector2d d = b - a;
        return std::array<double, 3>{(d.y() * a.x() - d.x() * a.y()) * inv, -d.y() * inv,
                                     d.x() * inv};
      };
      const std::array<double, 3> w0 = plane(u[1], u[2]), w1 = plane(u[2], u[0]);
      for (std::int64_t j = j0; j <= j1; ++j) {
        const double y = static_cast<double>(j);
        const double c0 = w0[0] + w0[2] * y, c1 = w1[0] + w1[2] * y;
        const std::size_t row = static_cast<std::size_t>(j - 1) * nx;
        // Samples more than a texel from the triangle along the row lose to the face that holds
        // them, so only the row's span is ranked.
        const auto [lo, hi] = detail::triangle_row_span(u, y);
        const std::int64_t first = std::max(i0, static_cast<std::int64_t>(std::ceil(lo - 1.0)));
        const std::int64_t last = std::min(i1, static_cast<std::int64_t>(std::floor(hi + 1.0)));
        for (std::int64_t i = first; i <= last; ++i) {
          const double x = static_cast<double>(i);
          const double l0 = c0 + w0[1] * x, l1 = c1 + w1[1] * x;
          const double score = std::min({l0, l1, 1.0 - l0 - l1});
          const std::size_t at = row + static_cast<std::size_t>(i - 1);
          if (score > best[at]) {
            best[at] = score;
            face[at] = f.idx();
          }
        }
      }
    }
    // A sample farther than this (in texels) from every triangle fell into a gap of the
    // embedding's round-off; closer, clamping its weights moves it onto the triangle.
    const double gap = 1e-6 * static_cast<double>(std::max(w, h));
    std::size_t fallbacks = 0;
    for (std::size_t at = 0; at < nx * ny; ++at) {
      const std::int64_t i = static_cast<std::int64_t>(at % nx) + 1;
      const std::int64_t j = static_cast<std::int64_t>(at / nx) + 1;
      const Vector2d p(static_cast<double>(i), static_cast<double>(j));
      Vector3d bary;
      bool held = false;
      if (face[at] != kInvalidIndex) {
        const auto& u = cs.corner_uv[face[at]];
        const double area2 = mesh::orient2(u[0], u[1], u[2]);
        bary = {mesh::orient2(u[1], u[2], p) / area2, mesh::orient2(u[2], u[0], p) / area2, 0.0};
        bary.z() = 1.0 - bary.x() - bary.y();
        held = bary.minCoeff() >= 0.0 || distance_to_triangle(u, p) <= gap;
      }
      if (!held) {
        double best_d = std::numeric_limits<double>::infinity();
        for (Face f : faces) {
          const double d = distance_to_triangle(cs.corner_uv[f.idx()], p);
          if (d < best_d) {
            best_d = d;
            face[at] = f.idx();
          }
        }
        if (face[at] == kInvalidIndex)
          throw MethodError(fmt::format("geometry image: chart {} has no faces", k));
        bary = nearest_barycentric(cs.corner_uv[face[at]], p);
        ++fallbacks;
      }
      put(slot(k, i, j), interpolate(Face(face[at]), bary));
    }
    return fallbacks;
  }

  // The rectangle's boundary samples, copied from the segments its loop walks.
  void border(Index k) const {
    const chart::ChartRectangle& r = cs.rectangles[k];
    const auto& loop = cs.borders.loops[k];
    const std::vector<std::int64_t> start = chart::step_offsets(cs.borders, k, r);
    const double tol = 1e-6 * static_cast<double>(std::max<std::int64_t>({r.width, r.height, 1}));
    for (std::size_t q = 0; q < loop.size(); ++q) {
      const chart::LoopStep& st = loop[q];
      const chart::Segment& s = cs.borders.segments[st.segment];
      const std::vector<Sample>& samples = segment[st.segment];
      const std::int64_t t = s.texels;
      // The step's ends must sit where the loop offsets say, or samples would land elsewhere.
      const Halfedge first =
          st.reversed ? cs.mesh.opposite(s.halfedges.back()) : s.halfedges.front();
      const Halfedge last =
          st.reversed ? cs.mesh.opposite(s.halfedges.front()) : s.halfedges.back();
      const Vector2d a = corner_uv(cs, cs.mesh.face(first), cs.mesh.from_vertex(first));
      const Vector2d b = corner_uv(cs, cs.mesh.face(last), cs.mesh.to_vertex(last));
      const auto at = [&](std::int64_t o) {
        return chart::rectangle_point(static_cast<double>(start[q] + o), r.width, r.height);
      };
      if ((a - at(0)).norm() > tol || (b - at(t)).norm() > tol)
        throw MethodError(fmt::format(
            "geometry image: chart {}: segment {} is not at texel offsets {}..{} of its boundary",
            k, st.segment, start[q], start[q] + t));
      for (std::int64_t o = 0; o <= t; ++o) {
        const Vector2d c = at(o);
        put(slot(k, std::llround(c.x()), std::llround(c.y())),
            samples[static_cast<std::size_t>(st.reversed ? t - o : o)]);
      }
    }
  }
};

void check_inputs(const chart::ChartSet& cs, const Atlas& atlas, const GeometryImageOptions& o) {
  if (o.threads < 0) throw UsageError(fmt::format("geometry image: threads {} < 0", o.threads));
  if (atlas.width < 1 || atlas.height < 1)
    throw UsageError(
        fmt::format("geometry image: the atlas is {}x{} pixels", atlas.width, atlas.height));
  if (atlas.textures.size() > 1)
    throw UsageError(fmt::format(
        "geometry image: the atlas has {} textures; lay them out in one with side_by_side()",
        atlas.textures.size()));
  if (cs.borders.loops.size() != cs.rectangles.size() ||
      cs.clustering.clusters.size() != cs.rectangles.size() ||
      cs.corner_uv.size() != cs.mesh.num_faces())
    throw UsageError("geometry image: the chart set's charts, loops and UVs disagree in size");
  if (const std::string problem = check_atlas(cs.rectangles, atlas); !problem.empty())
    throw UsageError("geometry image: " + problem);
}

}  // namespace

GeometryImage sample_geometry(const chart::ChartSet& cs, const Atlas& atlas,
                              const GeometryImageOptions& options) {
  const mesh::Stopwatch started;
  check_inputs(cs, atlas, options);
  GeometryImage out;
  out.width = atlas.width;
  out.height = atlas.height;
  const std::size_t pixels =
      static_cast<std::size_t>(atlas.width) * static_cast<std::size_t>(atlas.height);
  tbb::task_arena arena(mesh::arena_threads(options.threads));
  // Eigen's vectors start uninitialized: the images are zeroed in parallel, which spreads the
  // first touch of their pages (a 1024² atlas holds 48 MB) over the threads.
  out.positions.resize(pixels);
  if (options.normals) out.normals.resize(pixels);
  if (options.locations) out.locations.resize(pixels);
  out.mask.assign(pixels, 0);
  std::vector<Vector3d> vn;
  arena.execute([&] {
    tbb::parallel_invoke(
        [&] {
          mesh::parallel_for(pixels, 1 << 16, [&](std::size_t i) {
            out.positions[i].setZero();
            if (options.normals) out.normals[i].setZero();
          });
        },
        [&] {
          if (options.normals) vn = mesh::vertex_normals(cs.mesh);
        });
  });

  const std::size_t n_segments = cs.borders.segments.size();
  std::vector<std::vector<Sample>> segment(n_segments);
  std::vector<std::size_t> fallbacks(cs.rectangles.size(), 0);
  const ChartSampler sampler{cs, atlas, vn, segment, out};
  // Every segment and every chart is written by one task into its own slots (blocks do not
  // overlap), so the result is the same for any number of threads.
  arena.execute([&] {
    mesh::parallel_for(n_segments, 16, [&](std::size_t si) {
      segment[si] = segment_samples(cs, vn, static_cast<Index>(si));
    });
    mesh::parallel_for(cs.rectangles.size(), 1, [&](std::size_t k) {
      fallbacks[k] = sampler.interior(static_cast<Index>(k));
      sampler.border(static_cast<Index>(k));
    });
  });
  for (const auto& s : segment) out.border_samples += s.size();
  for (std::size_t f : fallbacks) out.nearest_face_fallbacks += f;
  for (std::uint8_t m : out.mask) out.samples += m;
  out.seconds = started.seconds();
  return out;
}

}  // namespace rectatlas::atlas
