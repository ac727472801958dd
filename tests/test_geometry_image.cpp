// Geometry images (atlas::sample_geometry), the baked checker texture, the preview through it and
// the OpenEXR writer.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/atlas/pictures.h>
#include <rectatlas/atlas/texture.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/writers/exr.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>

#include "exr_reader.h"
#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Built {
  chart::ChartSet cs;
  atlas::Atlas atlas;
};

Built build(const Mesh& mesh, int resolution, double chart_size = 0.09,
            bool seam_fallback = false) {
  cluster::ClusterOptions co;
  co.max_chart_radius = chart_size;
  co.seam_fallback = seam_fallback;
  chart::ChartOptions o;
  o.resolution = resolution;
  Built b{chart::parameterize(mesh, cluster::cluster(mesh, co), o), {}};
  b.atlas = atlas::pack(b.cs.rectangles);
  EXPECT_EQ(chart::check_chart_set(b.cs), "");
  EXPECT_EQ(atlas::check_atlas(b.cs.rectangles, b.atlas), "");
  return b;
}

const Built& creature() {
  static const Built b = build(shapes::make_shape(shapes::Shape::kCreature, 2000), 128);
  return b;
}

bool same_bits(const Vector3d& a, const Vector3d& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Vector2d uv_of(const chart::ChartSet& cs, Face f, Vertex v) {
  return cs.corner_uv[f.idx()][static_cast<std::size_t>(cs.mesh.corner_index(f, v))];
}

// The atlas pixel of every sample along one side of a segment, found from that side's UVs (not
// from the loops the sampler walks): the segment runs straight from its start vertex's UV to its
// end vertex's, `texels` samples apart.
std::vector<std::size_t> side_pixels(const Built& b, const atlas::GeometryImage& g, Index si,
                                     int side) {
  const chart::ChartSet& cs = b.cs;
  const chart::Segment& s = cs.borders.segments[si];
  const Halfedge h0 = side == 0 ? s.halfedges.front() : cs.mesh.opposite(s.halfedges.front());
  const Halfedge h1 = side == 0 ? s.halfedges.back() : cs.mesh.opposite(s.halfedges.back());
  const Index k = side == 0 ? s.chart : s.other_chart;
  const Vector2d start = uv_of(cs, cs.mesh.face(h0), s.start);
  const Vector2d end = uv_of(cs, cs.mesh.face(h1), s.end);
  EXPECT_NEAR((end - start).norm(), static_cast<double>(s.texels), 1e-6) << "segment " << si;
  std::vector<std::size_t> out;
  for (std::int64_t t = 0; t <= s.texels; ++t) {
    const Vector2d u =
        start + (end - start) * (static_cast<double>(t) / static_cast<double>(s.texels));
    const Vector2d q = atlas::atlas_position(b.atlas.charts[k], cs.rectangles[k], u);
    out.push_back(g.index(std::llround(q.x()), std::llround(q.y())));
  }
  return out;
}

// Every pixel of chart k's block, with its sample (i, j).
template <class Fn>
void for_each_sample(const Built& b, const atlas::GeometryImage& g, Fn&& fn) {
  for (Index k = 0; k < b.cs.rectangles.size(); ++k) {
    const chart::ChartRectangle& r = b.cs.rectangles[k];
    for (std::int64_t j = 0; j <= r.height; ++j)
      for (std::int64_t i = 0; i <= r.width; ++i) {
        const Vector2d q =
            atlas::atlas_position(b.atlas.charts[k], r, Vector2d(double(i), double(j)));
        fn(k, i, j, g.index(std::llround(q.x()), std::llround(q.y())));
      }
  }
}

TEST(GeometryImage, SharedBorderSamplesAreBitIdenticalInBothCharts) {
  const Built& b = creature();
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  std::size_t pairs = 0, shared = 0;
  for (Index si = 0; si < b.cs.borders.segments.size(); ++si) {
    const chart::Segment& s = b.cs.borders.segments[si];
    if (s.other_chart == kInvalidIndex) continue;
    ++shared;
    const std::vector<std::size_t> a = side_pixels(b, g, si, 0), o = side_pixels(b, g, si, 1);
    ASSERT_EQ(a.size(), o.size());
    for (std::size_t t = 0; t < a.size(); ++t) {
      ASSERT_EQ(g.mask[a[t]], 1) << "segment " << si << " offset " << t;
      ASSERT_EQ(g.mask[o[t]], 1) << "segment " << si << " offset " << t;
      EXPECT_TRUE(same_bits(g.positions[a[t]], g.positions[o[t]]))
          << "segment " << si << " offset " << t << ": " << g.positions[a[t]].transpose() << " vs "
          << g.positions[o[t]].transpose();
      EXPECT_TRUE(same_bits(g.normals[a[t]], g.normals[o[t]])) << "segment " << si;
      ++pairs;
    }
    // Segment ends are fixed vertices: exactly their position.
    EXPECT_TRUE(same_bits(g.positions[a.front()], b.cs.mesh.position(s.start)));
    EXPECT_TRUE(same_bits(g.positions[a.back()], b.cs.mesh.position(s.end)));
  }
  EXPECT_GT(shared, 20U);
  EXPECT_GT(pairs, 200U);
}

// An open cylinder of n_around × n_along quads as one cluster, unrolled into a rectangle and cut
// along its line of edges at angle 0: a chart that borders itself by construction. The quads are
// planar rectangles of the chord's width, so the unrolling is isometric.
struct UnrolledCylinder {
  Mesh mesh;
  cluster::Clustering clustering;
};

UnrolledCylinder unrolled_cylinder(std::size_t n_around, std::size_t n_along, double length) {
  UnrolledCylinder c{shapes::cylinder(n_around, n_along, 1.0, length), {}};
  const Mesh& mesh = c.mesh;
  const double n = static_cast<double>(n_around);
  const double chord = 2.0 * std::sin(std::numbers::pi / n);
  const Vector2d extent(n * chord, length);
  // The column of a vertex: its angle in steps of 2π / n_around.
  const auto column = [&](Vertex v) {
    const Vector3d& p = mesh.position(v);
    const long i = std::lround(std::atan2(p.y(), p.x()) / (2.0 * std::numbers::pi) * n);
    return i < 0 ? i + static_cast<long>(n_around) : i;
  };
  cluster::Clustering& cl = c.clustering;
  cl.face_cluster.assign(mesh.num_faces(), 0);
  cl.by_criteria.assign(mesh.num_faces(), 1);
  cl.corner_uv.resize(mesh.num_faces());
  cl.clusters.resize(1);
  cluster::Cluster& k = cl.clusters[0];
  double closest = std::numeric_limits<double>::infinity();
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    std::array<long, 3> col{};
    for (int j = 0; j < 3; ++j) col[j] = column(vs[j]);
    // A face of the last column has its column-0 corners at the far end of the rectangle.
    const bool wraps = *std::max_element(col.begin(), col.end()) == static_cast<long>(n_around) - 1;
    std::array<Vector3d, 3> p;
    for (int j = 0; j < 3; ++j) {
      const long i = wraps && col[j] == 0 ? static_cast<long>(n_around) : col[j];
      cl.corner_uv[f.idx()][j] =
          Vector2d(static_cast<double>(i) * chord, mesh.position(vs[j]).z()) - 0.5 * extent;
      p[j] = mesh.position(vs[j]);
    }
    k.faces.push_back(f);
    k.area += mesh::face_area(mesh, f);
    k.max_distortion = std::max(k.max_distortion, cluster::distortion(p, cl.corner_uv[f.idx()]));
    const auto& u = cl.corner_uv[f.idx()];
    const double d = ((u[0] + u[1] + u[2]) / 3.0).norm();
    if (d < closest) {
      closest = d;
      k.frame.centre_face = f;
    }
  }
  // The frame of a uniform rectangle: centred, axes along its sides, aspect sqrt(w / h).
  k.frame.aspect = Vector2d(std::sqrt(extent.x() / extent.y()), std::sqrt(extent.y() / extent.x()));
  k.extent = extent;
  k.rectangularity = 1.0;
  cl.edge_seam.assign(mesh.num_edges(), 0);
  for (Edge e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e, 0);
    if (column(mesh.from_vertex(h)) == 0 && column(mesh.to_vertex(h)) == 0 &&
        !mesh.is_boundary(h) && !mesh.is_boundary(mesh.opposite(h)))
      cl.edge_seam[e.idx()] = 1;
  }
  return c;
}

TEST(GeometryImage, SeamOfAChartBorderingItselfIsBitIdentical) {
  const UnrolledCylinder cylinder = unrolled_cylinder(24, 12, 3.0);
  ASSERT_EQ(cluster::check_clustering(cylinder.mesh, cylinder.clustering), "");
  std::size_t cut = 0;
  for (const std::uint8_t s : cylinder.clustering.edge_seam) cut += s;
  ASSERT_EQ(cut, 12U);  // one edge per row of quads
  chart::ChartOptions o;
  o.resolution = 96;
  Built b{chart::parameterize(cylinder.mesh, cylinder.clustering, o), {}};
  b.atlas = atlas::pack(b.cs.rectangles);
  ASSERT_EQ(chart::check_chart_set(b.cs), "");
  ASSERT_EQ(atlas::check_atlas(b.cs.rectangles, b.atlas), "");
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  std::size_t seams = 0, pairs = 0;
  for (Index si = 0; si < b.cs.borders.segments.size(); ++si) {
    const chart::Segment& s = b.cs.borders.segments[si];
    if (s.other_chart == kInvalidIndex) continue;
    seams += s.other_chart == s.chart ? 1 : 0;
    const std::vector<std::size_t> a = side_pixels(b, g, si, 0), o = side_pixels(b, g, si, 1);
    ASSERT_EQ(a.size(), o.size());
    for (std::size_t t = 0; t < a.size(); ++t) {
      ASSERT_EQ(g.mask[a[t]], 1) << "segment " << si << " offset " << t;
      ASSERT_EQ(g.mask[o[t]], 1) << "segment " << si << " offset " << t;
      // Two different samples of the atlas, the two sides of the cut.
      EXPECT_NE(a[t], o[t]) << "segment " << si << " offset " << t;
      EXPECT_TRUE(same_bits(g.positions[a[t]], g.positions[o[t]])) << "segment " << si;
      EXPECT_TRUE(same_bits(g.normals[a[t]], g.normals[o[t]])) << "segment " << si;
      // On the cut: the line at angle 0 of the unit cylinder.
      EXPECT_NEAR(g.positions[a[t]].x(), 1.0, 1e-12) << "segment " << si;
      EXPECT_NEAR(g.positions[a[t]].y(), 0.0, 1e-12) << "segment " << si;
      ++pairs;
    }
    EXPECT_TRUE(same_bits(g.positions[a.front()], b.cs.mesh.position(s.start)));
    EXPECT_TRUE(same_bits(g.positions[a.back()], b.cs.mesh.position(s.end)));
  }
  EXPECT_GE(seams, 1U) << "no chart borders itself";
  EXPECT_GT(pairs, 20U);  // the seam is 3 units long, about 45 texels at this resolution
}

TEST(GeometryImage, CoversEveryChartSampleAndNothingElse) {
  const Built& b = creature();
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  ASSERT_EQ(g.width, b.atlas.width);
  ASSERT_EQ(g.height, b.atlas.height);
  std::vector<std::uint8_t> expected(g.mask.size(), 0);
  std::size_t samples = 0;
  for_each_sample(b, g, [&](Index, std::int64_t, std::int64_t, std::size_t at) {
    expected[at] = 1;
    ++samples;
  });
  EXPECT_EQ(g.mask, expected);
  EXPECT_EQ(g.samples, samples);
  EXPECT_EQ(g.nearest_face_fallbacks, 0U);
  for (std::size_t at = 0; at < g.mask.size(); ++at) {
    if (g.mask[at] != 0) {
      EXPECT_NEAR(g.normals[at].norm(), 1.0, 1e-12) << "pixel " << at;
    } else {
      EXPECT_EQ(g.positions[at], Vector3d::Zero());
    }
  }
}

// The point of the chart-k face whose UV triangle holds (i, j) best, in long double.
Vector3d invert_chart_map(const chart::ChartSet& cs, Index k, double i, double j) {
  long double best = -std::numeric_limits<long double>::infinity();
  Vector3d out = Vector3d::Zero();
  for (Face f : cs.clustering.clusters[k].faces) {
    const auto& u = cs.corner_uv[f.idx()];
    const auto cross = [](const Vector2d& a, const Vector2d& b, long double px, long double py) {
      return (static_cast<long double>(b.x()) - a.x()) * (py - a.y()) -
             (static_cast<long double>(b.y()) - a.y()) * (px - a.x());
    };
    const long double area = cross(u[0], u[1], u[2].x(), u[2].y());
    const long double l0 = cross(u[1], u[2], i, j) / area, l1 = cross(u[2], u[0], i, j) / area;
    const long double l2 = 1.0L - l0 - l1;
    const long double score = std::min({l0, l1, l2});
    if (score > best) {
      best = score;
      const auto v = cs.mesh.vertices(f);
      for (int c = 0; c < 3; ++c)
        out[c] =
            static_cast<double>(l0 * cs.mesh.position(v[0])[c] + l1 * cs.mesh.position(v[1])[c] +
                                l2 * cs.mesh.position(v[2])[c]);
    }
  }
  return out;
}

TEST(GeometryImage, FlatGridIsThePiecewiseLinearMapExactly) {
  const Built b = build(shapes::grid(12, 8, 3.0, 2.0), 64);
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  const double diagonal = std::hypot(3.0, 2.0);
  double worst = 0.0;
  for_each_sample(b, g, [&](Index k, std::int64_t i, std::int64_t j, std::size_t at) {
    const Vector3d want = invert_chart_map(b.cs, k, double(i), double(j));
    worst = std::max(worst, (g.positions[at] - want).norm());
    EXPECT_EQ(g.positions[at].z(), 0.0);
    // Interpolated, a sample on the grid's edge may land an ulp or so outside.
    EXPECT_GE(g.positions[at].x(), -1e-12);
    EXPECT_LE(g.positions[at].x(), 3.0 + 1e-12);
    EXPECT_EQ(g.normals[at], Vector3d(0.0, 0.0, 1.0));
  });
  EXPECT_LE(worst, 1e-12 * diagonal);
}

TEST(GeometryImage, SamplesLieOnTheCube) {
  const Built b = build(shapes::cube(3), 64);
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  for (std::size_t at = 0; at < g.mask.size(); ++at) {
    if (g.mask[at] == 0) continue;
    EXPECT_NEAR(g.positions[at].cwiseAbs().maxCoeff(), 1.0, 1e-12) << "pixel " << at;
  }
}

// Distance from p to the triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double distance_to_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                            const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

TEST(GeometryImage, SamplesLieOnTheSurface) {
  const Built& b = creature();
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  const Mesh& mesh = b.cs.mesh;
  const double tol = 1e-9 * mesh::bounding_box(mesh).diagonal();
  std::size_t checked = 0;
  for (std::size_t at = 0; at < g.mask.size(); at += 7) {  // a spread-out subset
    if (g.mask[at] == 0) continue;
    double d = std::numeric_limits<double>::infinity();
    for (Face f : mesh.faces()) {
      const auto v = mesh.vertices(f);
      d = std::min(d, distance_to_triangle(g.positions[at], mesh.position(v[0]),
                                           mesh.position(v[1]), mesh.position(v[2])));
    }
    EXPECT_LE(d, tol) << "pixel " << at;
    ++checked;
  }
  EXPECT_GT(checked, 500U);
}

TEST(GeometryImage, SameBitsForAnyThreadCount) {
  const Built& b = creature();
  atlas::GeometryImageOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const atlas::GeometryImage a = atlas::sample_geometry(b.cs, b.atlas, one);
  const atlas::GeometryImage c = atlas::sample_geometry(b.cs, b.atlas, three);
  ASSERT_EQ(a.positions.size(), c.positions.size());
  EXPECT_EQ(
      std::memcmp(a.positions.data(), c.positions.data(), a.positions.size() * sizeof(Vector3d)),
      0);
  EXPECT_EQ(std::memcmp(a.normals.data(), c.normals.data(), a.normals.size() * sizeof(Vector3d)),
            0);
  EXPECT_EQ(a.mask, c.mask);
}

TEST(GeometryImage, PositionsOnlyKeepsThePositionsBitForBit) {
  const Built& b = creature();
  atlas::GeometryImageOptions positions_only;
  positions_only.normals = false;
  const atlas::GeometryImage full = atlas::sample_geometry(b.cs, b.atlas);
  const atlas::GeometryImage lean = atlas::sample_geometry(b.cs, b.atlas, positions_only);
  EXPECT_TRUE(lean.normals.empty());
  ASSERT_EQ(lean.positions.size(), full.positions.size());
  EXPECT_EQ(std::memcmp(lean.positions.data(), full.positions.data(),
                        full.positions.size() * sizeof(Vector3d)),
            0);
  EXPECT_EQ(lean.mask, full.mask);
  EXPECT_EQ(lean.samples, full.samples);
  // The checker bake reads positions only: the same texture either way.
  EXPECT_EQ(atlas::bake_checker_texture(b.cs, b.atlas, lean).rgba,
            atlas::bake_checker_texture(b.cs, b.atlas, full).rgba);
  // Writing normals it does not hold is refused, not written as zeros.
  const std::string path = (std::filesystem::temp_directory_path() / "ra_no_normals.exr").string();
  try {
    io::write_geometry_exr(path, lean, io::GeometryChannel::kNormals);
    ADD_FAILURE() << "normals written from an image without normals";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("no normals"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(GeometryImage, RejectsBadInputs) {
  const Built& b = creature();
  atlas::GeometryImageOptions bad;
  bad.threads = -1;
  EXPECT_THROW(atlas::sample_geometry(b.cs, b.atlas, bad), UsageError);
  atlas::Atlas missing = b.atlas;
  missing.charts.pop_back();
  EXPECT_THROW(atlas::sample_geometry(b.cs, missing), UsageError);
  atlas::Atlas small = b.atlas;
  small.width -= 1;
  EXPECT_THROW(atlas::sample_geometry(b.cs, small), UsageError);
}

TEST(GeometryImage, ExrRoundTripIsBitExactAndTopRowFirst) {
  const Built& b = creature();
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  const std::filesystem::path path = test::scratch_dir("geometry_exr") / "positions.exr";
  for (const auto channel : {io::GeometryChannel::kPositions, io::GeometryChannel::kNormals}) {
    const io::FloatImage want = io::geometry_float_image(g, channel);
    io::write_geometry_exr(path.string(), g, channel);
    const test::Exr got = test::load_exr(path);
    ASSERT_EQ(got.width, g.width);
    ASSERT_EQ(got.height, g.height);
    EXPECT_EQ(std::memcmp(got.rgba.data(), want.rgba.data(), want.rgba.size() * sizeof(float)), 0);
    // EXR row 0 is the atlas's top row y = H - 1.
    const auto& values = channel == io::GeometryChannel::kPositions ? g.positions : g.normals;
    for (int x = 0; x < got.width; ++x) {
      const std::size_t at = g.index(x, g.height - 1);
      EXPECT_EQ(got.rgba[4 * x + 0], static_cast<float>(values[at].x()));
      EXPECT_EQ(got.rgba[4 * x + 3], g.mask[at] != 0 ? 1.0F : 0.0F);
    }
  }
  EXPECT_THROW(io::write_exr(path.string(), io::FloatImage{}), UsageError);
  std::filesystem::remove_all(path.parent_path());
}

// ---- the baked checker texture and the preview ----

Vector2d atlas_uv_at(const Built& b, const std::vector<std::array<Vector2d, 3>>& uv, Face f,
                     Vertex v) {
  return uv[f.idx()][static_cast<std::size_t>(b.cs.mesh.corner_index(f, v))];
}

TEST(Texture, BilinearLookupsAgreeAcrossEveryBorder) {
  const Built& b = creature();
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  const render::Image texture = atlas::bake_checker_texture(b.cs, b.atlas, g);
  const auto uv = atlas::atlas_uv(b.cs, b.atlas);
  const Mesh& mesh = b.cs.mesh;
  std::size_t lookups = 0, differ_when_misaligned = 0;
  double worst = 0.0;
  for (const chart::Segment& s : b.cs.borders.segments) {
    if (s.other_chart == kInvalidIndex) continue;
    for (Halfedge h : s.halfedges) {
      const Face fa = mesh.face(h), fb = mesh.face(mesh.opposite(h));
      const Vertex p = mesh.from_vertex(h), q = mesh.to_vertex(h);
      for (double l : {0.125, 0.5, 0.875}) {
        const Vector2d ua = (1 - l) * atlas_uv_at(b, uv, fa, p) + l * atlas_uv_at(b, uv, fa, q);
        const Vector2d ub = (1 - l) * atlas_uv_at(b, uv, fb, p) + l * atlas_uv_at(b, uv, fb, q);
        const Eigen::Vector3f ca = atlas::sample_bilinear(texture, ua);
        const Eigen::Vector3f cb = atlas::sample_bilinear(texture, ub);
        worst = std::max(worst, static_cast<double>((ca - cb).cwiseAbs().maxCoeff()));
        ++lookups;
        // The same lookup at the mirrored point must differ somewhere, or this test could
        // not see a misaligned border.
        const Vector2d um = l * atlas_uv_at(b, uv, fb, p) + (1 - l) * atlas_uv_at(b, uv, fb, q);
        if ((ca - atlas::sample_bilinear(texture, um)).cwiseAbs().maxCoeff() > 1.0F / 255.0F)
          ++differ_when_misaligned;
      }
    }
  }
  EXPECT_GT(lookups, 300U);
  EXPECT_LE(worst, 1.0 / 255.0);
  EXPECT_GT(differ_when_misaligned, lookups / 20);
}

TEST(Texture, CheckerFollowsTheSurfaceAndChartSamplesAreOpaque) {
  const Built& b = creature();
  const atlas::GeometryImage g = atlas::sample_geometry(b.cs, b.atlas);
  atlas::TextureOptions o;
  o.tint = 0.0;  // plain grey: light cells 255, dark ones the `dark` fraction
  o.dilate = 0;
  const render::Image t = atlas::bake_checker_texture(b.cs, b.atlas, g, o);
  ASSERT_EQ(t.width, b.atlas.width);
  ASSERT_EQ(t.height, b.atlas.height);
  // The documented lattice: cubes of checker_texels / γ, a quarter cell off the box's centre;
  // light where the cell coordinates sum to an even number.
  const double cell = o.checker_texels / b.cs.gamma;
  const mesh::BoundingBox box = mesh::bounding_box(b.cs.mesh);
  const Vector3d origin = 0.5 * (box.min + box.max) + Vector3d::Constant(0.25 * cell);
  const std::uint8_t dark_value = render::linear_to_srgb8(static_cast<float>(o.dark));
  std::size_t light = 0, dark = 0;
  for (std::int64_t y = 0; y < g.height; ++y)
    for (std::int64_t x = 0; x < g.width; ++x) {
      const std::size_t at = g.index(x, y);
      const auto px = t.at(static_cast<int>(x), static_cast<int>(g.height - 1 - y));
      EXPECT_EQ(px[3], g.mask[at] != 0 ? 255 : 0);
      if (g.mask[at] == 0) continue;
      EXPECT_EQ(px[0], px[1]);
      const Vector3d c = ((g.positions[at] - origin) / cell).array().floor();
      const bool even = std::fmod(std::abs(c.x() + c.y() + c.z()), 2.0) == 0.0;
      if (px[0] == 255) {
        ++light;
        EXPECT_TRUE(even) << "pixel " << x << ", " << y;
      } else if (px[0] == dark_value) {
        ++dark;
        EXPECT_FALSE(even) << "pixel " << x << ", " << y;
      }
    }
  // Cells of 8 texels with a one-texel ramp: most samples are fully light or fully dark.
  EXPECT_GT(light, g.samples / 5);
  EXPECT_GT(dark, g.samples / 5);
  EXPECT_THROW(atlas::bake_checker_texture(b.cs, b.atlas, atlas::GeometryImage{}, o), UsageError);
  o.checker_texels = 0.0;
  EXPECT_THROW(atlas::bake_checker_texture(b.cs, b.atlas, g, o), UsageError);
}

TEST(Preview, RendersThroughTheAtlasTexture) {
  const Built& b = creature();
  atlas::PictureOptions po;
  po.view_size = 96;
  po.views = 1;
  // A texture of one colour: every lit pixel of the preview is that colour, shaded.
  const render::Image solid(static_cast<int>(b.atlas.width), static_cast<int>(b.atlas.height),
                            {255, 0, 0, 255});
  const render::Image shown = atlas::preview_picture(b.cs, b.atlas, solid, po);
  const auto background = [&](int x, int y) {
    const auto p = shown.at(x, y);
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
  };
  std::size_t covered = 0, red = 0;
  for (int y = 0; y < shown.height; ++y)
    for (int x = 0; x < shown.width; ++x) {
      if (background(x, y)) continue;
      ++covered;
      // Red, or red blended with the white background along the silhouette (antialiasing).
      const auto p = shown.at(x, y);
      EXPECT_EQ(p[1], p[2]);
      EXPECT_GE(p[0], p[1]);
      red += p[0] > 0 && p[1] == 0 ? 1 : 0;
    }
  EXPECT_GT(covered, 1000U);
  EXPECT_GT(red, covered * 9 / 10);
  // The default preview is the baked checker texture's.
  const render::Image baked = atlas::bake_checker_texture(
      b.cs, b.atlas, atlas::sample_geometry(b.cs, b.atlas), atlas::TextureOptions{});
  EXPECT_EQ(atlas::preview_picture(b.cs, b.atlas, po).rgba,
            atlas::preview_picture(b.cs, b.atlas, baked, po).rgba);
  EXPECT_THROW(atlas::preview_picture(b.cs, b.atlas, render::Image(3, 3), po), UsageError);
}

}  // namespace
}  // namespace rectatlas
