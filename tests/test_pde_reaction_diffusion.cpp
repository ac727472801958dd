// Reaction–diffusion on the chart grids: a pattern forms, the run is bit-identical on 1 and 2
// threads, a constant state stays constant, an unstable explicit step is refused, implicit
// and explicit steps agree, the written pattern has no seam (bilinear lookups on both sides of
// every border agree exactly), and the CLI's outputs and exit codes.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/reaction_diffusion.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

struct Made {
  AtlasResult made;
  atlas::Atlas single;
  pde::ChartGrids grids;
};

Made torus_grids(int resolution) {
  Made m;
  AtlasOptions o;
  o.chart.resolution = resolution;
  m.made = make_atlas(shapes::torus(48, 24, 1.0, 0.4), o);
  m.single = atlas::side_by_side(m.made.atlas);
  m.grids = pde::make_chart_grids(m.made.charts, m.single);
  return m;
}

// Standard deviation of a field over the surface samples (owner copies).
double spread(const pde::ChartGrids& g, const pde::ChartField<float>& f) {
  double s = 0.0, s2 = 0.0;
  const std::size_t n = g.topology.num_samples();
  for (std::size_t p = 0; p < n; ++p) {
    const double v = f.values[g.halo.owner_slot[p]];
    s += v;
    s2 += v * v;
  }
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}

TEST(PdeReactionDiffusion, PatternsFormAndRunsAreThreadIndependent) {
  const Made m = torus_grids(RECTATLAS_TEST_ASAN ? 96 : 160);
  for (auto model : {pde::ReactionModel::kTuring, pde::ReactionModel::kGrayScott}) {
    pde::ReactionDiffusionOptions o;
    o.model = model;
    o.steps = RECTATLAS_TEST_ASAN ? 600 : 2000;
    pde::ReactionDiffusionResult one, two;
    mesh::in_arena(1, [&] { one = pde::reaction_diffusion(m.grids, o); });
    mesh::in_arena(2, [&] { two = pde::reaction_diffusion(m.grids, o); });
    ASSERT_EQ(one.steps, o.steps);
    EXPECT_EQ(one.a.values, two.a.values);
    EXPECT_EQ(one.b.values, two.b.values);
    // Turing starts at a = 4 ± 0 (β alone is noisy), Gray–Scott from spots: a pattern is a
    // spread of a well beyond that.
    const double s = spread(m.grids, one.a);
    std::printf("model %d: %d steps of dt %.3g, a's spread %.3g, %zu samples mass-scaled\n",
                static_cast<int>(model), one.steps, one.dt, s, one.samples_scaled);
    EXPECT_GT(s, model == pde::ReactionModel::kTuring ? 0.5 : 0.1);
    for (float v : one.a.values) ASSERT_FALSE(std::isinf(v));
  }
}

TEST(PdeReactionDiffusion, UnstableExplicitStepsAreRefusedAndImplicitOnesAgree) {
  const Made m = torus_grids(64);
  pde::ReactionDiffusionOptions o;
  o.mass_scaling = false;
  o.dt = 1.0;
  o.steps = 10;
  try {
    (void)pde::reaction_diffusion(m.grids, o);
    FAIL() << "an explicit dt above the limit ran";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos) << e.what();
  }
  o.dt = std::nan("");
  EXPECT_THROW((void)pde::reaction_diffusion(m.grids, o), UsageError);
  // A small step: backward and forward Euler differ by O(dt) per unit time.
  o.model = pde::ReactionModel::kGrayScott;
  o.dt = 0.0;
  o.steps = 200;
  const pde::ReactionDiffusionResult ex = pde::reaction_diffusion(m.grids, o);
  o.dt = ex.dt;
  o.steps_kind = pde::StepKind::kImplicit;
  const pde::ReactionDiffusionResult im = pde::reaction_diffusion(m.grids, o);
  EXPECT_TRUE(im.implicit);
  double diff = 0.0, size = 0.0;
  for (std::size_t p = 0; p < m.grids.topology.num_samples(); ++p) {
    const std::size_t s = m.grids.halo.owner_slot[p];
    diff = std::max(diff, static_cast<double>(std::abs(ex.b.values[s] - im.b.values[s])));
    size = std::max(size, static_cast<double>(std::abs(ex.b.values[s])));
  }
  std::printf("implicit vs explicit after 200 steps of dt %.3g: max |dv| %.3g of %.3g\n", ex.dt,
              diff, size);
  EXPECT_LT(diff, 0.05 * size);
}

// With no reaction (s = 0) the constant start is a steady state: the stencil's weights sum to
// zero at every sample, mass-scaled or not.
TEST(PdeReactionDiffusion, AConstantStateStaysConstant) {
  const Made m = torus_grids(96);
  pde::ReactionDiffusionOptions o;
  o.turing.s = 0.0;
  o.turing.beta_spread = 0.0;
  o.steps = 20;
  const pde::ReactionDiffusionResult r = pde::reaction_diffusion(m.grids, o);
  for (std::size_t p = 0; p < m.grids.topology.num_samples(); ++p)
    ASSERT_EQ(r.a.values[m.grids.halo.owner_slot[p]], 4.0f);
}

// Bilinear lookups of the atlas image at 16 points of every texel edge of every seam run, from
// both charts, give the same float: the border samples are one value, written in both blocks.
TEST(PdeReactionDiffusion, ThePatternHasNoSeam) {
  const Made m = torus_grids(RECTATLAS_TEST_ASAN ? 64 : 128);
  pde::ReactionDiffusionOptions o;
  o.model = pde::ReactionModel::kGrayScott;
  o.steps = 300;
  const pde::ReactionDiffusionResult r = pde::reaction_diffusion(m.grids, o);
  const std::vector<float> image = pde::to_atlas_image(m.grids, m.single, r.a);
  const std::int64_t w = m.single.width;
  const auto lookup = [&](double x, double y) {
    const auto x0 = static_cast<std::int64_t>(std::floor(x)),
               y0 = static_cast<std::int64_t>(std::floor(y));
    const auto fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    const auto px = [&](std::int64_t a, std::int64_t b) {
      return fx == 0.0f && a > x0 ? 0.0f : fy == 0.0f && b > y0 ? 0.0f : image[b * w + a];
    };
    return (1 - fx) * (1 - fy) * px(x0, y0) + fx * (1 - fy) * px(x0 + 1, y0) +
           (1 - fx) * fy * px(x0, y0 + 1) + fx * fy * px(x0 + 1, y0 + 1);
  };
  const pde::TexelTopology& t = m.grids.topology;
  std::size_t lookups = 0;
  float worst = 0.0f;
  for (Index k = 0; k < t.num_charts(); ++k)
    for (const pde::SideRun& run : t.runs[k]) {
      if (run.run.neighbour == kInvalidIndex) continue;
      const Index nb = run.run.neighbour;
      for (std::int64_t e = 0; e < run.run.texels; ++e) {
        const auto p0 = chart::side_sample(run.run.side, run.run.begin + e, t.rectangles[k]);
        const auto p1 = chart::side_sample(run.run.side, run.run.begin + e + 1, t.rectangles[k]);
        const pde::Texel q0 = run.to_neighbour.apply({p0[0], p0[1]});
        const pde::Texel q1 = run.to_neighbour.apply({p1[0], p1[1]});
        const auto a0 = atlas::atlas_pixel(m.single.charts[k], t.rectangles[k], p0[0], p0[1]);
        const auto a1 = atlas::atlas_pixel(m.single.charts[k], t.rectangles[k], p1[0], p1[1]);
        const auto b0 = atlas::atlas_pixel(m.single.charts[nb], t.rectangles[nb], q0[0], q0[1]);
        const auto b1 = atlas::atlas_pixel(m.single.charts[nb], t.rectangles[nb], q1[0], q1[1]);
        for (int s = 0; s < 16; ++s) {
          const double u = s / 16.0;
          const float va = lookup(a0[0] + u * (a1[0] - a0[0]), a0[1] + u * (a1[1] - a0[1]));
          const float vb = lookup(b0[0] + u * (b1[0] - b0[0]), b0[1] + u * (b1[1] - b0[1]));
          worst = std::max(worst, std::abs(va - vb));
          ++lookups;
        }
      }
    }
  std::printf("seam mismatch over %zu lookups: max %.3g\n", lookups, worst);
  ASSERT_GT(lookups, 1000u);
  EXPECT_EQ(worst, 0.0f);
}

TEST(PdeReactionDiffusion, CliWritesItsFilesAndRefusesBadParameters) {
  const std::filesystem::path dir = test::scratch_dir("cli_rd");
  ASSERT_EQ(test::run_cli("-q demo --shape torus --triangles 1000 -o '" + dir.string() + "/demo'")
                .exit_code,
            0);
  const std::string obj = (dir / "demo" / "torus.obj").string();
  const std::string out = (dir / "rd").string();
  const test::CliRun run = test::run_cli("-q reaction-diffusion '" + obj + "' -o '" + out +
                                         "' --resolution 96 --steps 200 --model gray-scott");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* f : {"pattern.png", "pattern.exr", "preview.png", "mesh.glb", "report.json"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / f)) << f;
  std::ifstream in(std::filesystem::path(out) / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["steps"], 200);
  EXPECT_GT(report["samples"].get<std::size_t>(), 1000u);
  EXPECT_FALSE(report["implicit"].get<bool>());
  EXPECT_GT(report["sample_updates_per_second"].get<double>(), 0.0);
  const test::CliRun nan = test::run_cli("-q reaction-diffusion '" + obj + "' -o '" + out +
                                         "2' --resolution 64 --feed nan");
  EXPECT_EQ(nan.exit_code, 2) << nan.output;
  const test::CliRun unstable = test::run_cli("-q reaction-diffusion '" + obj + "' -o '" + out +
                                              "3' --resolution 64 --dt 1 --no-mass-scaling");
  EXPECT_EQ(unstable.exit_code, 2) << unstable.output;
  EXPECT_NE(unstable.output.find("stability limit"), std::string::npos) << unstable.output;
  EXPECT_FALSE(std::filesystem::exists(out + "3"));
  // From the atlas folder the demo wrote: the same samples as from the mesh at its resolution.
  const std::string folder = (dir / "demo").string();
  const test::CliRun from_folder =
      test::run_cli("-q reaction-diffusion '" + folder + "' -o '" + out + "4' --steps 20");
  ASSERT_EQ(from_folder.exit_code, 0) << from_folder.output;
  std::ifstream in4(std::filesystem::path(out + "4") / "report.json");
  EXPECT_EQ(nlohmann::json::parse(in4)["input"]["kind"], "atlas folder");
  // A folder without its atlas.json is refused as bad input, and nothing is written.
  std::filesystem::remove(dir / "demo" / "atlas.json");
  const test::CliRun broken =
      test::run_cli("-q reaction-diffusion '" + folder + "' -o '" + out + "5' --steps 20");
  EXPECT_EQ(broken.exit_code, 3) << broken.output;
  EXPECT_NE(broken.output.find("atlas.json"), std::string::npos) << broken.output;
  EXPECT_FALSE(std::filesystem::exists(out + "5"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rectatlas
