// Quality floors on the shared meshes: rectatlas::make_atlas at its defaults (what `rectatlas
// atlas` computes, minus the pictures) must keep SE, PE, TE and the chart count near the figures
// measured on each mesh, so that a change which lowers the atlases' quality fails here instead
// of passing the end-to-end tests' SE > 0.

#include <rectatlas/io/read.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <string>

#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

struct Measured {
  const char* name;    // ../shared/meshes/<name>.obj
  std::size_t charts;  // charts.rectangles.size()
  double se, pe, te;   // AtlasResult::metrics
  bool under_asan;     // run in the ASan build too (a few seconds there; the others 10–30 s)
};

// Measured 2026-12-23 on main at 75ccdce and again at 04d057d (the same figures), Release, with
//   build/release/tests/rectatlas_tests --gtest_filter='*QualityFloors.*'
// which prints each mesh's figures; they were identical at 1, 2 and all threads on every mesh,
// and in the clang ASan build.
//   mesh                 charts  SE      PE      TE
//   spot                     51  0.8512  0.9336  0.7947
//   fandisk                  93  0.9105  0.9380  0.8540
//   demosthenes-low-res      61  0.8751  0.9442  0.8262
//   feline                   72  0.8529  0.9409  0.8025
//   stanford-bunny           55  0.8687  0.9383  0.8151
//   horse                    69  0.8374  0.9435  0.7900
//   gargoyle                185  0.8582  0.9340  0.8016
//   dragon                  455  0.7807  0.9361  0.7309
const Measured kMeshes[] = {
    {"spot", 51, 0.8512, 0.9336, 0.7947, true},
    {"fandisk", 93, 0.9105, 0.9380, 0.8540, true},
    {"demosthenes-low-res", 61, 0.8751, 0.9442, 0.8262, true},
    {"feline", 72, 0.8529, 0.9409, 0.8025, false},
    {"stanford-bunny", 55, 0.8687, 0.9383, 0.8151, false},
    {"horse", 69, 0.8374, 0.9435, 0.7900, false},
    {"gargoyle", 185, 0.8582, 0.9340, 0.8016, false},
    {"dragon", 455, 0.7807, 0.9361, 0.7309, false},
};

// The margins under the figures. The atlas is deterministic (the same at any thread count,
// asserted below), so they are room for changes of the method, not for noise: the canonical frame
// of 75ccdce moved the figures by at most 0.005 (fandisk SE 0.9057 → 0.9105, PE 0.9425 → 0.9380;
// dragon 460 → 455 charts), while turning off fair borders and junction moves lowers SE by
// 0.012–0.034 and TE by 0.011–0.032, which fails on every mesh.
constexpr double kSeMargin = 0.015;
constexpr double kPeMargin = 0.01;
constexpr double kTeMargin = 0.015;
constexpr double kChartsSpread = 0.2;  // the chart count may move by ±20%

void PrintTo(const Measured& m, std::ostream* os) { *os << m.name; }

std::string mesh_name(const testing::TestParamInfo<Measured>& info) {
  std::string s = info.param.name;
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

// Why `m` cannot run here, or empty when it can.
std::string why_not_here(const Measured& m) {
  const fs::path path = fs::path(RECTATLAS_SHARED_MESHES) / (std::string(m.name) + ".obj");
  if (!fs::exists(path))
    return path.string() + " is missing (../shared/meshes must sit beside the checkout)";
  if (RECTATLAS_TEST_ASAN && !m.under_asan)
    return std::string("Release only: ") + m.name +
           " takes 10-30 s under ASan; spot, fandisk and demosthenes-low-res run there";
  return {};
}

Mesh read(const Measured& m) {
  return io::read_mesh(
             (fs::path(RECTATLAS_SHARED_MESHES) / (std::string(m.name) + ".obj")).string())
      .mesh;
}

class QualityFloors : public testing::TestWithParam<Measured> {};

TEST_P(QualityFloors, AtTheDefaults) {
  const Measured& want = GetParam();
  if (const std::string why = why_not_here(want); !why.empty()) GTEST_SKIP() << why;
  const AtlasResult r = make_atlas(read(want));
  const atlas::Metrics& m = r.metrics;
  const std::size_t charts = r.charts.rectangles.size();
  std::printf("%-20s charts %4zu  SE %.4f  PE %.4f  TE %.4f\n", want.name, charts,
              m.stretch_efficiency, m.packing_efficiency, m.texture_efficiency);
  EXPECT_GE(m.stretch_efficiency, want.se - kSeMargin);
  EXPECT_GE(m.packing_efficiency, want.pe - kPeMargin);
  EXPECT_GE(m.texture_efficiency, want.te - kTeMargin);
  const double n = static_cast<double>(want.charts);
  EXPECT_GE(static_cast<double>(charts), std::floor((1.0 - kChartsSpread) * n));
  EXPECT_LE(static_cast<double>(charts), std::ceil((1.0 + kChartsSpread) * n));
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, QualityFloors, testing::ValuesIn(kMeshes), mesh_name);

AtlasResult on_threads(const Mesh& mesh, int threads) {
  AtlasOptions o;
  o.chart.threads = o.cluster.threads = threads;
  return make_atlas(mesh, o);
}

// The figures above hold on any machine only if the atlas does not depend on the thread count:
// the same charts, texel coordinates, packing and metrics, bit for bit.
class QualityFloorsThreads : public testing::TestWithParam<Measured> {};

TEST_P(QualityFloorsThreads, SameAtlasOnOneAndTwoThreads) {
  const Measured& want = GetParam();
  if (const std::string why = why_not_here(want); !why.empty()) GTEST_SKIP() << why;
  if (RECTATLAS_TEST_ASAN)
    GTEST_SKIP() << "Release only: 12-22 s under ASan, which finds no races; the floors above "
                    "run there on all cores";
  const Mesh mesh = read(want);
  const AtlasResult a = on_threads(mesh, 1), b = on_threads(mesh, 2);
  EXPECT_EQ(a.metrics.stretch_efficiency, b.metrics.stretch_efficiency);
  EXPECT_EQ(a.metrics.packing_efficiency, b.metrics.packing_efficiency);
  EXPECT_EQ(a.metrics.texture_efficiency, b.metrics.texture_efficiency);
  EXPECT_EQ(a.charts.gamma, b.charts.gamma);
  EXPECT_EQ(a.charts.clustering.face_cluster, b.charts.clustering.face_cluster);
  ASSERT_EQ(a.charts.rectangles.size(), b.charts.rectangles.size());
  for (std::size_t k = 0; k < a.charts.rectangles.size(); ++k) {
    EXPECT_EQ(a.charts.rectangles[k].width, b.charts.rectangles[k].width) << "chart " << k;
    EXPECT_EQ(a.charts.rectangles[k].height, b.charts.rectangles[k].height) << "chart " << k;
    EXPECT_EQ(a.atlas.charts[k].x, b.atlas.charts[k].x) << "chart " << k;
    EXPECT_EQ(a.atlas.charts[k].y, b.atlas.charts[k].y) << "chart " << k;
    EXPECT_EQ(a.atlas.charts[k].rotated, b.atlas.charts[k].rotated) << "chart " << k;
  }
  ASSERT_EQ(a.charts.corner_uv.size(), b.charts.corner_uv.size());
  EXPECT_EQ(std::memcmp(a.charts.corner_uv.data(), b.charts.corner_uv.data(),
                        a.charts.corner_uv.size() * sizeof a.charts.corner_uv[0]),
            0);
}

const Measured kSmallMeshes[] = {kMeshes[0], kMeshes[1]};
INSTANTIATE_TEST_SUITE_P(SmallSharedMeshes, QualityFloorsThreads, testing::ValuesIn(kSmallMeshes),
                         mesh_name);

}  // namespace
}  // namespace rectatlas
