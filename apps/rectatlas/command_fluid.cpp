// `rectatlas fluid MESH|ATLAS_DIR -o DIR`: stable fluids on the surface (paper §7, "Real-Time
// Fluid Flow on Surfaces"), written as frames of the dye on the mesh, one animation, the final
// dye and velocity as atlas images and a report.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/pictures.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/fluid.h>
#include <rectatlas/render/render.h>
#include <rectatlas/writers/exr.h>
#include <rectatlas/writers/webp.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "atlas_image.h"
#include "atlas_report.h"
#include "commands.h"
#include "dye_picture.h"
#include "fluid_forces.h"
#include "output_dir.h"
#include "pde_input.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

using Eigen::Vector3d;

struct FluidCommandOptions {
  PdeInputOptions input;
  std::string out_dir;
  int steps = 600;
  double dt = 0.02;
  double viscosity = 0.0;
  std::vector<std::string> jets;
  std::string forces;
  int frames = 40;
  double initial_speed = -1.0;  // D/s; −1: the forces' (0 by default)
  std::uint64_t seed = 1;
  double tolerance = 1e-4;
  bool overwrite = false;
};

// The dyes over the atlas, interleaved per pixel, NaN where no chart is.
std::vector<float> dye_image(const pde::ChartGrids& grids, const atlas::Atlas& atlas,
                             const pde::FluidSolver& f, int dyes) {
  const auto pixels = static_cast<std::size_t>(atlas.width * atlas.height);
  std::vector<float> out(pixels * static_cast<std::size_t>(dyes));
  for (int d = 0; d < dyes; ++d) {
    const std::vector<double> one =
        pde::to_atlas_image(grids, atlas, f.dye(d), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t p = 0; p < pixels; ++p)
      out[p * static_cast<std::size_t>(dyes) + static_cast<std::size_t>(d)] =
          static_cast<float>(one[p]);
  }
  return out;
}

nlohmann::json jets_json(const std::vector<pde::Jet>& jets) {
  nlohmann::json out = nlohmann::json::array();
  for (const pde::Jet& j : jets)
    out.push_back({{"position", {j.position[0], j.position[1], j.position[2]}},
                   {"direction", {j.direction[0], j.direction[1], j.direction[2]}},
                   {"strength", j.strength},
                   {"radius", j.radius},
                   {"start", j.start},
                   {"end", std::isfinite(j.end) ? nlohmann::json(j.end) : nlohmann::json()},
                   {"dye", j.dye},
                   {"dye_rate", j.dye_rate}});
  return out;
}

int run_fluid(FluidCommandOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  if (opt.frames > opt.steps)
    throw UsageError(fmt::format("--frames {} is more than --steps {}", opt.frames, opt.steps));
  OutputDir out(opt.out_dir, opt.input.path, opt.overwrite);
  Progress progress(global.quiet);
  const int threads = usable_threads(opt.input.atlas.chart.threads);
  const PdeInput in = load_pde_input(opt.input, progress);
  const atlas::Atlas& single = in.atlas;
  require_atlas_image_fits(in, opt.input.path, "the dye and velocity images take");
  const std::span<const Vector3d> input_vertices(
      in.charts.mesh.positions().data(),
      std::min(in.input_vertices, in.charts.mesh.num_vertices()));
  Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vector3d& x : in.charts.mesh.positions()) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double diagonal = (hi - lo).norm();
  FluidForces forces;
  if (!opt.forces.empty()) forces = read_forces(opt.forces, input_vertices, diagonal);
  for (const std::string& j : opt.jets) {
    forces.jets.push_back(parse_jet(j, input_vertices, diagonal));
    forces.given = true;
  }

  mesh::Stopwatch lap;
  pde::ChartGrids grids;
  std::vector<render::Image> frames;
  nlohmann::json energy = nlohmann::json::array(), totals = nlohmann::json::array(),
                 frame_steps = nlohmann::json::array();
  pde::FluidStepStats last;
  pde::FluidOptions fo;
  double seconds_grids = 0.0, seconds_steps = 0.0, seconds_frames = 0.0;
  long long poisson_iterations = 0;
  pde::TraceCounts counts;
  pde::FluidSolver::Seconds stage;
  std::vector<float> final_dye;
  pde::ChartField<Vector3d> velocity;
  mesh::in_arena(threads, [&] {
    progress.stage("chart grids");
    pde::GridOptions go;
    go.threads = threads;
    grids = pde::make_chart_grids(in.charts, single, go);
    seconds_grids = lap.lap();
    if (!forces.given) {
      std::vector<Vector3d> surface;
      for (std::size_t slot : grids.halo.owner_slot)
        surface.push_back(grids.positions.values[slot]);
      forces = default_forces(surface, diagonal, opt.steps * opt.dt);
    }
    int dyes = std::max(forces.dyes, 1);
    for (const pde::Jet& j : forces.jets) dyes = std::max(dyes, j.dye + 1);
    fo.dt = opt.dt;
    fo.viscosity = opt.viscosity * diagonal * diagonal;
    fo.dyes = std::min(dyes, pde::kMaxDyes);
    fo.jets = forces.jets;
    fo.initial_speed =
        (opt.initial_speed >= 0.0 ? opt.initial_speed : forces.initial_speed) * diagonal;
    fo.seed = opt.seed;
    fo.poisson.tolerance = opt.tolerance;
    progress.stage("fluid set-up");
    pde::FluidSolver f(grids, fo);
    progress.stage(fmt::format("{} fluid steps", opt.steps));
    int next_frame = 0;
    for (int s = 1; s <= opt.steps; ++s) {
      mesh::Stopwatch step_time;
      last = f.step();
      seconds_steps += step_time.seconds();
      poisson_iterations += last.poisson.iterations;
      progress.fraction(static_cast<double>(s) / opt.steps);
      // Frame n after step ⌈(n + 1)·steps / frames⌉: the last frame is the last step.
      if (s * static_cast<long long>(opt.frames) >= (next_frame + 1LL) * opt.steps) {
        mesh::Stopwatch frame_time;
        const std::vector<float> image = dye_image(grids, single, f, fo.dyes);
        const render::Image texture = dye_texture(image, fo.dyes, single.width, single.height);
        frames.push_back(atlas::preview_picture(in.charts, single, texture));
        energy.push_back(f.kinetic_energy());
        nlohmann::json t = nlohmann::json::array();
        for (int d = 0; d < fo.dyes; ++d) t.push_back(f.total_dye(d));
        totals.push_back(t);
        frame_steps.push_back(s);
        if (s == opt.steps) final_dye = image;
        ++next_frame;
        seconds_frames += frame_time.seconds();
      }
    }
    // The divergence the last projection left (step() does not measure it).
    last.divergence_after = f.divergence();
    counts = f.trace_counts();
    stage = f.seconds();
    velocity = f.velocity();
  });
  lap.lap();
  progress.stage("writing");
  const std::filesystem::path dir = out.path();
  for (std::size_t n = 0; n < frames.size(); ++n)
    render::write_png((dir / fmt::format("frame_{:03d}.png", n)).string(), frames[n]);
  io::write_animated_webp((dir / "animation.webp").string(), frames);
  {
    const auto pixels = static_cast<std::size_t>(single.width * single.height);
    std::array<std::vector<float>, 3> dye;
    for (int d = 0; d < fo.dyes; ++d) {
      dye[d].resize(pixels);
      for (std::size_t p = 0; p < pixels; ++p)
        dye[d][p] = final_dye[p * static_cast<std::size_t>(fo.dyes) + static_cast<std::size_t>(d)];
    }
    io::write_exr((dir / "dye.exr").string(),
                  float_atlas_image<float>(
                      single.width, single.height,
                      {&dye[0], fo.dyes > 1 ? &dye[1] : nullptr, fo.dyes > 2 ? &dye[2] : nullptr}));
    const std::vector<Vector3d> v =
        pde::to_atlas_image(grids, single, velocity,
                            Vector3d(Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())));
    std::array<std::vector<float>, 3> xyz;
    for (int a = 0; a < 3; ++a) {
      xyz[a].resize(pixels);
      for (std::size_t p = 0; p < pixels; ++p) xyz[a][p] = static_cast<float>(v[p][a]);
    }
    io::write_exr(
        (dir / "velocity.exr").string(),
        float_atlas_image<float>(single.width, single.height, {&xyz[0], &xyz[1], &xyz[2]}));
  }
  const double seconds_writing = lap.lap();
  const std::size_t samples = grids.topology.num_samples();
  nlohmann::json report = {
      {"format", "rectatlas-fluid"},
      {"version", 1},
      {"steps", opt.steps},
      {"dt", opt.dt},
      {"viscosity", opt.viscosity},
      {"viscosity_mesh_units", fo.viscosity},
      {"diagonal", diagonal},
      {"dyes", fo.dyes},
      {"seed", opt.seed},
      {"initial_speed", fo.initial_speed},
      {"jets", jets_json(fo.jets)},
      {"default_jets", !forces.given},
      {"samples", samples},
      {"steps_per_second", seconds_steps > 0.0 ? opt.steps / seconds_steps : 0.0},
      {"divergence_before", last.divergence_before},
      {"divergence_after", last.divergence_after},
      {"poisson",
       {{"tolerance", opt.tolerance},
        {"last_iterations", last.poisson.iterations},
        {"last_residual", last.poisson.residual},
        {"mean_iterations",
         opt.steps > 0 ? static_cast<double>(poisson_iterations) / opt.steps : 0.0}}},
      {"frames", frames.size()},
      {"frame_steps", frame_steps},
      {"kinetic_energy", energy},
      {"total_dye", totals},
      {"traces",
       {{"per_step", counts.traces},
        {"side_crossings", counts.side_crossings},
        {"corner_crossings", counts.corner_crossings},
        {"stopped_after_hops", counts.stopped_at_vertex},
        {"stopped_at_boundary", counts.stopped_at_boundary}}},
      {"extraordinary_vertices", grids.topology.extraordinary},
      {"atlas", {{"width", single.width}, {"height", single.height}}},
      {"input", in.report}};
  report["seconds"] = {{"input", in.seconds},
                       {"grids", seconds_grids},
                       {"setup", stage.setup},
                       {"steps", seconds_steps},
                       {"reconstruct", stage.reconstruct},
                       {"advect_dye", stage.advect_dye},
                       {"viscosity", stage.viscosity},
                       {"advect_velocity", stage.advect_velocity},
                       {"forces", stage.forces},
                       {"projection", stage.projection},
                       {"frames", seconds_frames},
                       {"writing", seconds_writing},
                       {"total", start.seconds()}};
  report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  write_text_file((dir / "report.json").string(), report.dump(2) + "\n");
  out.finish();
  progress.done();
  std::printf(
      "fluid: %d steps of %.3g s on %zu samples, %.1f steps/s, divergence %.3g -> %.3g\nwrote "
      "%s/frame_000.png … frame_%03zu.png, animation.webp, dye.exr, velocity.exr, report.json\n",
      opt.steps, opt.dt, samples, seconds_steps > 0.0 ? opt.steps / seconds_steps : 0.0,
      last.divergence_before, last.divergence_after, out.folder().string().c_str(),
      frames.empty() ? std::size_t{0} : frames.size() - 1);
  return 0;
}

}  // namespace

std::function<int()> add_fluid_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<FluidCommandOptions>();
  CLI::App* cmd = add_pde_command(
      app, "fluid",
      "Stable fluids on the surface (paper §7): DIR/frame_NNN.png, animation.webp, dye.exr, "
      "velocity.exr, report.json",
      opt->input, opt->out_dir);
  cmd->add_option("--steps", opt->steps, "Steps")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--dt", opt->dt, "Seconds per step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--viscosity", opt->viscosity,
                  "Kinematic viscosity in D^2/s (D the bounding-box diagonal)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--jet", opt->jets,
                  "A jet: x,y,z (or vN, input vertex N),dx,dy,dz[,strength D/s^2[,radius "
                  "D[,start s[,end s[,dye]]]]]; repeatable. Without --jet or --forces, three "
                  "default jets with three dyes");
  cmd->add_option("--forces", opt->forces, "Jets and settings as JSON (docs/pde.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frames", opt->frames, "Frames of the dye to write")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--initial-speed", opt->initial_speed,
                  "RMS speed in D/s of a seeded random divergence-free start (default: the "
                  "forces file's, else 0)");
  cmd->add_option("--seed", opt->seed, "Seed of the random start")->capture_default_str();
  cmd->add_option("--tolerance", opt->tolerance,
                  "Relative residual of the pressure solve each step")
      ->check(CLI::Range(1e-14, 1.0))
      ->capture_default_str();
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_fluid(*opt, global); };
}

}  // namespace rectatlas::cli
