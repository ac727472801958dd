#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/param/stretch.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace rectatlas {
namespace {

using param::face_stretch;
using param::FaceStretch;
using param::stretch_summary;
using P3 = std::array<Eigen::Vector3d, 3>;
using UV = std::array<Eigen::Vector2d, 3>;

// A right triangle in a tilted plane, and its isometric flattening (same edge lengths).
P3 tilted() {
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 2) / 3.0;   // unit
  const Eigen::Vector3d w = Eigen::Vector3d(2, -2, 1) / 3.0;  // unit, ⟂ u
  const Eigen::Vector3d o(0.3, -1.0, 5.0);
  return {o, o + 2.0 * u, o + 1.5 * w};
}
UV flat() { return {Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(0, 1.5)}; }

UV mapped(const UV& uv, double sx, double sy) {
  UV r;
  for (std::size_t i = 0; i < 3; ++i) r[i] = Eigen::Vector2d(sx * uv[i].x(), sy * uv[i].y());
  return r;
}

TEST(Stretch, IsometryIsOne) {
  const FaceStretch s = face_stretch(tilted(), flat());
  EXPECT_NEAR(s.l2, 1.0, 1e-14);
  EXPECT_NEAR(s.linf, 1.0, 1e-14);
  EXPECT_NEAR(s.gamma_min, 1.0, 1e-7);  // sqrt of a difference: only half the digits
  EXPECT_NEAR(s.uv_area, 1.5, 1e-15);
  EXPECT_NEAR(s.surface_area, 1.5, 1e-14);
  EXPECT_FALSE(s.flipped);
}

TEST(Stretch, RotatedAndTranslatedUvIsStillAnIsometry) {
  const double c = std::cos(0.7), sn = std::sin(0.7);
  UV uv = flat();
  for (auto& q : uv)
    q = Eigen::Vector2d(c * q.x() - sn * q.y() + 4.0, sn * q.x() + c * q.y() - 2.0);
  const FaceStretch s = face_stretch(tilted(), uv);
  EXPECT_NEAR(s.l2, 1.0, 1e-13);
  EXPECT_NEAR(s.linf, 1.0, 1e-13);
}

TEST(Stretch, UniformScaleOfUvHalvesStretch) {
  // UV twice as large: a unit texture step covers half a unit of surface, S_s = S_t = 1/2.
  const FaceStretch s = face_stretch(tilted(), mapped(flat(), 2.0, 2.0));
  EXPECT_NEAR(s.l2, 0.5, 1e-14);
  EXPECT_NEAR(s.linf, 0.5, 1e-14);
  EXPECT_NEAR(s.gamma_min, 0.5, 1e-7);
  EXPECT_NEAR(s.uv_area, 6.0, 1e-14);
  // The summary first scales UV area to surface area, which undoes the factor 2.
  const std::vector<P3> p = {tilted()};
  const std::vector<UV> uv = {mapped(flat(), 2.0, 2.0)};
  const param::StretchSummary sum = stretch_summary(p, uv);
  EXPECT_NEAR(sum.l2, 1.0, 1e-14);
  EXPECT_NEAR(sum.efficiency, 1.0, 1e-13);
  EXPECT_NEAR(sum.max_linf, 1.0, 1e-14);
  EXPECT_EQ(sum.flipped, 0u);
}

TEST(Stretch, AnisotropicMapDirection) {
  // Surface (x, y, 0) ↦ UV (x, 2y). The formula differentiates the surface with respect to the
  // texture: p(s, t) = (s, t/2, 0), so S_s = (1, 0, 0), S_t = (0, 1/2, 0). Hence Γ = 1 (along s)
  // and γ = 0.5 (along t, where the texture is stretched over the surface: texels are denser),
  // L2 = sqrt((1 + 1/4) / 2).
  const P3 p = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  const UV uv = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 2)};
  const FaceStretch s = face_stretch(p, uv);
  EXPECT_NEAR(s.linf, 1.0, 1e-15);
  EXPECT_NEAR(s.gamma_min, 0.5, 1e-15);
  EXPECT_NEAR(s.l2, std::sqrt(0.625), 1e-15);
  // Normalized (UV area 1 → 1/2, a factor 1/sqrt(2) on lengths): L2 = sqrt(1.25), SE = 0.8.
  const std::vector<P3> ps = {p};
  const std::vector<UV> uvs = {uv};
  const param::StretchSummary sum = stretch_summary(ps, uvs);
  EXPECT_NEAR(sum.l2, std::sqrt(1.25), 1e-14);
  EXPECT_NEAR(sum.efficiency, 0.8, 1e-14);
  EXPECT_NEAR(sum.max_linf, std::sqrt(2.0), 1e-14);
}

TEST(Stretch, ShearHasTheRightSingularValues) {
  // p(s, t) = (s + t, t, 0): Jacobian [[1, 1], [0, 1]], singular values (sqrt 5 ± 1) / 2.
  const P3 p = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0)};
  const UV uv = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)};
  const FaceStretch s = face_stretch(p, uv);
  EXPECT_NEAR(s.linf, (std::sqrt(5.0) + 1.0) / 2.0, 1e-14);
  EXPECT_NEAR(s.gamma_min, (std::sqrt(5.0) - 1.0) / 2.0, 1e-14);
  EXPECT_NEAR(s.l2, std::sqrt(1.5), 1e-14);
  EXPECT_NEAR(s.linf * s.gamma_min, s.surface_area / s.uv_area, 1e-14);
}

TEST(Stretch, FlippedAndDegenerateFaces) {
  const UV mirrored = mapped(flat(), -1.0, 1.0);
  const FaceStretch f = face_stretch(tilted(), mirrored);
  EXPECT_TRUE(f.flipped);
  EXPECT_LT(f.uv_area, 0.0);
  EXPECT_EQ(f.l2, std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.linf, std::numeric_limits<double>::infinity());
  const UV collinear = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2)};
  const FaceStretch d = face_stretch(tilted(), collinear);
  EXPECT_FALSE(d.flipped);
  EXPECT_EQ(d.uv_area, 0.0);
  EXPECT_EQ(d.l2, std::numeric_limits<double>::infinity());

  const std::vector<P3> p = {tilted(), tilted()};
  const std::vector<UV> uv = {flat(), mirrored};
  const param::StretchSummary s = stretch_summary(p, uv);
  EXPECT_EQ(s.flipped, 1u);
  EXPECT_EQ(s.l2, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.efficiency, 0.0);
}

TEST(Stretch, ZeroSurfaceAreaFacesAreIgnored) {
  const P3 sliver = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)};
  const FaceStretch z = face_stretch(sliver, flat());
  EXPECT_EQ(z.surface_area, 0.0);
  EXPECT_TRUE(std::isfinite(z.l2));
  const std::vector<P3> p = {tilted(), sliver};
  const std::vector<UV> uv = {flat(), mapped(flat(), 1e-3, 1e-3)};
  const param::StretchSummary s = stretch_summary(p, uv);
  EXPECT_NEAR(s.l2, 1.0, 1e-5);  // the sliver's tiny UV area barely changes the normalization
}

TEST(Stretch, SummaryOfAFlatGridIsScaleInvariant) {
  const Mesh m = shapes::grid(7, 5, 3.0, 2.0);
  for (double scale : {1e-4, 1.0, 1e4}) {
    std::vector<P3> p;
    std::vector<UV> uv;
    for (Face f : m.faces()) {
      P3 tri;
      UV t;
      const auto v = m.vertices(f);
      for (std::size_t i = 0; i < 3; ++i) {
        tri[i] = scale * m.position(v[i]);
        // (x, y) ↦ (x, 2y) on every face: normalized L2 = sqrt(1.25) as in the single face.
        t[i] = Eigen::Vector2d(tri[i].x(), 2.0 * tri[i].y());
      }
      p.push_back(tri);
      uv.push_back(t);
    }
    const param::StretchSummary s = stretch_summary(p, uv);
    EXPECT_NEAR(s.l2, std::sqrt(1.25), 1e-12) << scale;
    EXPECT_NEAR(s.efficiency, 0.8, 1e-12) << scale;
    EXPECT_EQ(s.flipped, 0u);
  }
}

TEST(Stretch, NormalizedL2IsAtLeastOne) {
  // Sander et al. 2001: after area normalization the mesh L2 is ≥ 1, equal only for a
  // similarity. A non-uniform per-face scale gives strictly more.
  const std::vector<P3> p = {tilted(), tilted()};
  const std::vector<UV> uv = {flat(), mapped(flat(), 3.0, 3.0)};
  const param::StretchSummary s = stretch_summary(p, uv);
  EXPECT_GT(s.l2, 1.0 + 1e-3);
  EXPECT_LT(s.efficiency, 1.0);
}

TEST(Stretch, SizeMismatchThrows) {
  const std::vector<P3> p = {tilted()};
  const std::vector<UV> uv;
  EXPECT_THROW(stretch_summary(p, uv), UsageError);
  const param::StretchSummary empty = stretch_summary({}, {});
  EXPECT_EQ(empty.efficiency, 0.0);
}

}  // namespace
}  // namespace rectatlas
