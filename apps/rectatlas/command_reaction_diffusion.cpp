// `rectatlas reaction-diffusion MESH|ATLAS_DIR -o DIR`: a Turing or Gray–Scott pattern grown on
// the chart grids (paper §7, "Texture Synthesis"), written as atlas images, a preview and a GLB.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/pictures.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/reaction_diffusion.h>
#include <rectatlas/render/render.h>
#include <rectatlas/writers/exr.h>
#include <rectatlas/writers/glb.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "atlas_image.h"
#include "atlas_report.h"
#include "commands.h"
#include "output_dir.h"
#include "pde_input.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

struct RdCommandOptions {
  PdeInputOptions input;
  std::string out_dir;
  std::string model = "turing";
  pde::ReactionDiffusionOptions rd;
  bool implicit = false;
  bool overwrite = false;
};

struct Range {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
};

Range range_of(const std::vector<float>& image) {
  Range r;
  for (float v : image)
    if (std::isfinite(v)) {
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
  return r;
}

// The pattern as an sRGB texture over the atlas, row 0 at the top: a dark blue to warm white
// ramp over the first species' range, mid grey where no chart is.
render::Image pattern_texture(const std::vector<float>& image, std::int64_t w, std::int64_t h,
                              const Range& r) {
  render::Image t;
  t.width = static_cast<int>(w);
  t.height = static_cast<int>(h);
  t.rgba.assign(static_cast<std::size_t>(4 * w * h), 0);
  const Eigen::Vector3f low(0.02f, 0.05f, 0.25f), high(1.0f, 0.85f, 0.55f), none(0.2f, 0.2f, 0.2f);
  const float span = r.hi > r.lo ? r.hi - r.lo : 1.0f;
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const float v = image[static_cast<std::size_t>(y * w + x)];
      const float q = std::clamp((v - r.lo) / span, 0.0f, 1.0f);
      const Eigen::Vector3f c = std::isfinite(v) ? Eigen::Vector3f(low + q * (high - low)) : none;
      const auto px = render::opaque_srgb8(c);
      std::copy(px.begin(), px.end(), t.rgba.begin() + 4 * ((h - 1 - y) * w + x));
    }
  return t;
}

nlohmann::json parameters_json(const pde::ReactionDiffusionOptions& o) {
  if (o.model == pde::ReactionModel::kTuring)
    return {{"s", o.turing.s},
            {"da", o.turing.da},
            {"db", o.turing.db},
            {"beta", o.turing.beta},
            {"beta_spread", o.turing.beta_spread}};
  return {{"du", o.gray_scott.du},
          {"dv", o.gray_scott.dv},
          {"feed", o.gray_scott.feed},
          {"kill", o.gray_scott.kill},
          {"spot_density", o.gray_scott.spot_density}};
}

int run_rd(RdCommandOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  OutputDir out(opt.out_dir, opt.input.path, opt.overwrite);
  Progress progress(global.quiet);
  // load_pde_input() runs Phase I and II on the same usable threads.
  const int threads = usable_threads(opt.input.atlas.chart.threads);
  const PdeInput in = load_pde_input(opt.input, progress);
  const atlas::Atlas& single = in.atlas;
  require_atlas_image_fits(in, opt.input.path, "the pattern images take");
  pde::ReactionDiffusionOptions rd = opt.rd;
  rd.model = opt.model == "turing" ? pde::ReactionModel::kTuring : pde::ReactionModel::kGrayScott;
  rd.steps_kind = opt.implicit ? pde::StepKind::kImplicit : pde::StepKind::kExplicit;
  rd.progress = [&](int done, int total) {
    progress.fraction(static_cast<double>(done) / std::max(1, total));
    return true;
  };
  mesh::Stopwatch lap;
  pde::ChartGrids grids;
  pde::ReactionDiffusionResult r;
  std::vector<float> image_a, image_b;
  double seconds_grids = 0.0;
  mesh::in_arena(threads, [&] {
    progress.stage("chart grids");
    pde::GridOptions go;
    go.threads = threads;
    grids = pde::make_chart_grids(in.charts, single, go);
    seconds_grids = lap.lap();
    progress.stage(fmt::format("{} steps", opt.model));
    r = pde::reaction_diffusion(grids, rd);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    image_a = pde::to_atlas_image(grids, single, r.a, nan);
    image_b = pde::to_atlas_image(grids, single, r.b, nan);
  });
  lap.lap();
  progress.stage("writing");
  const std::filesystem::path dir = out.path();
  const Range ra = range_of(image_a), rb = range_of(image_b);
  const render::Image texture = pattern_texture(image_a, single.width, single.height, ra);
  render::write_png((dir / "pattern.png").string(), texture);
  io::write_exr(
      (dir / "pattern.exr").string(),
      float_atlas_image<float>(single.width, single.height, {&image_a, &image_b, nullptr}));
  render::write_png((dir / "preview.png").string(),
                    atlas::preview_picture(in.charts, single, texture));
  io::write_glb((dir / "mesh.glb").string(), in.charts, single, texture);
  const double seconds_writing = lap.lap();
  const std::size_t samples = grids.topology.num_samples();
  nlohmann::json report = {
      {"format", "rectatlas-reaction-diffusion"},
      {"version", 1},
      {"model", opt.model},
      {"parameters", parameters_json(rd)},
      {"seed", rd.seed},
      {"steps", r.steps},
      {"stopped", r.stopped},
      {"dt", r.dt},
      {"stable_dt", r.stable_dt},
      {"implicit", r.implicit},
      {"length", r.length},
      {"samples", samples},
      {"samples_mass_scaled", r.samples_scaled},
      {"mass_added", r.mass_added},
      {"solver_iterations", r.solver_iterations},
      {"extraordinary_vertices", grids.topology.extraordinary},
      {"boundary_extraordinary_vertices", grids.topology.boundary_extraordinary},
      {"atlas", {{"width", single.width}, {"height", single.height}}},
      {"range", {{"a", {ra.lo, ra.hi}}, {"b", {rb.lo, rb.hi}}}},
      {"sample_updates_per_second",
       r.seconds_steps > 0.0 ? static_cast<double>(samples) * r.steps / r.seconds_steps : 0.0},
      {"input", in.report}};
  report["seconds"] = {{"input", in.seconds},        {"grids", seconds_grids},
                       {"setup", r.seconds_setup},   {"steps", r.seconds_steps},
                       {"writing", seconds_writing}, {"total", start.seconds()}};
  report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  write_text_file((dir / "report.json").string(), report.dump(2) + "\n");
  out.finish();
  progress.done();
  std::printf(
      "%s pattern: %d steps of dt %.3g (%s) on %zu samples in %.2f s\nwrote %s/"
      "pattern.png, pattern.exr, preview.png, mesh.glb, report.json\n",
      opt.model.c_str(), r.steps, r.dt, r.implicit ? "implicit" : "explicit", samples,
      r.seconds_steps, out.folder().string().c_str());
  return 0;
}

}  // namespace

std::function<int()> add_reaction_diffusion_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<RdCommandOptions>();
  CLI::App* cmd = add_pde_command(
      app, "reaction-diffusion",
      "Grow a Turing or Gray-Scott pattern on the surface (paper §7): DIR/pattern.png, "
      "pattern.exr, preview.png, mesh.glb, report.json",
      opt->input, opt->out_dir);
  cmd->add_option("--model", opt->model, "turing (Turk 1991 spots) or gray-scott (stripes)")
      ->check(CLI::IsMember({"turing", "gray-scott"}))
      ->capture_default_str();
  cmd->add_option("--steps", opt->rd.steps, "Steps, 0 for the default (4000)")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  cmd->add_option("--seed", opt->rd.seed, "Seed of the random start")->capture_default_str();
  cmd->add_option("--dt", opt->rd.dt,
                  "Model time per step, 0 for the largest stable one (at most 1)")
      ->capture_default_str();
  cmd->add_option("--length", opt->rd.length,
                  "The models' unit length on the surface, 0 for the mean sample spacing "
                  "(a pattern k times coarser needs about k^2 times the steps)")
      ->capture_default_str();
  cmd->add_flag("--implicit", opt->implicit,
                "Implicit diffusion steps (conjugate gradients): any dt is stable");
  cmd->add_flag("!--no-mass-scaling", opt->rd.mass_scaling,
                "Refuse an explicit dt above the stability limit instead of giving the few "
                "stiffest samples more mass");
  pde::TuringParameters& t = opt->rd.turing;
  pde::GrayScottParameters& g = opt->rd.gray_scott;
  cmd->add_option("--turing-s", t.s, "Turing: reaction rate s (smaller, larger spots)")
      ->capture_default_str();
  cmd->add_option("--da", t.da, "Turing: diffusion of a")->capture_default_str();
  cmd->add_option("--db", t.db, "Turing: diffusion of b")->capture_default_str();
  cmd->add_option("--beta", t.beta, "Turing: mean of beta")->capture_default_str();
  cmd->add_option("--beta-spread", t.beta_spread, "Turing: random spread of beta")
      ->capture_default_str();
  cmd->add_option("--du", g.du, "Gray-Scott: diffusion of u")->capture_default_str();
  cmd->add_option("--dv", g.dv, "Gray-Scott: diffusion of v")->capture_default_str();
  cmd->add_option("--feed", g.feed, "Gray-Scott: feed rate F")->capture_default_str();
  cmd->add_option("--kill", g.kill, "Gray-Scott: kill rate k")->capture_default_str();
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_rd(*opt, global); };
}

}  // namespace rectatlas::cli
