#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/atlas/pictures.h>
#include <rectatlas/atlas/texture.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pipeline/make_atlas.h>
#include <rectatlas/writers/exr.h>
#include <rectatlas/writers/glb.h>

#include <fmt/format.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <optional>

#include "atlas_report.h"
#include "commands.h"
#include "mesh_report.h"
#include "output_dir.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

struct AtlasCommandOptions {
  std::string file;
  std::string out_dir;
  AtlasOptions atlas;
  mesh::RepairOptions repair;
  bool overwrite = false;
};

// rectatlas::make_atlas with progress on stderr; its failures name the file.
AtlasResult made_atlas(const Mesh& mesh, AtlasOptions options, const std::string& name,
                       Progress& progress, const cluster::Clustering* clustered) {
  options.cluster.progress = clustering_progress(progress);
  options.chart.progress = [&](const std::string& stage) { progress.stage(stage); };
  options.progress = options.chart.progress;
  if (clustered == nullptr) progress.stage("clustering");
  try {
    return make_atlas(mesh, options, clustered);
  } catch (const MethodError& e) {
    throw MethodError(name + ": " + e.what());
  }
}

void write_atlas(const AtlasResult& made, const AtlasOptions& options,
                 const nlohmann::json& input_report, const std::string& name, OutputDir& out,
                 Progress& progress, mesh::Stopwatch start);

// What the refinement did, in the report's "input" (under "refined" and "auto_refine"), and a
// note on stderr when --refine auto compared the two atlases.
void report_refinement(const AtlasResult& made, nlohmann::json& report, const std::string& name,
                       bool quiet) {
  const RefineReport& r = made.refine;
  if (r.refined) {
    report["refined"] = refinement_json(r.max_edge, r.split, r.faces_before, made.mesh.num_faces());
    note_if_refinement_stopped(name, r.max_edge, r.split, made.mesh.num_faces(), quiet);
  }
  if (!r.coarse) return;
  const auto te = [](const std::optional<double>& x) {
    return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
  };
  report["auto_refine"] = {{"mean_longest_edge", r.mean_longest_edge},
                           {"chart_radius", r.chart_radius},
                           {"compared", r.compared},
                           {"texture_efficiency_unrefined", te(r.te_unrefined)},
                           {"texture_efficiency_refined", te(r.te_refined)},
                           {"kept", r.refined ? "refined" : "unrefined"}};
  if (quiet) return;
  const std::string bisected =
      fmt::format("bisecting the edges longer than {} x it", kAutoRefineRatio);
  const std::string what =
      !r.compared  ? fmt::format("the atlas as it is has SE {:.3f}, so it was kept",
                                 made.metrics.stretch_efficiency)
      : !r.refined ? std::string("bisecting the long edges did not raise TE, so they were kept")
      : r.te_unrefined
          ? fmt::format("{} raised TE from {:.3f} to {:.3f}", bisected, *r.te_unrefined,
                        *r.te_refined)
          : fmt::format("the mesh as it is failed, {} gave TE {:.3f}", bisected, *r.te_refined);
  std::fprintf(stderr,
               "rectatlas: note: %s: the triangles are large against the charts (mean longest "
               "edge %.3g x the chart radius): %s (--refine 0 keeps the mesh)\n",
               name.c_str(), r.mean_longest_edge / r.chart_radius, what.c_str());
}

int run_atlas(AtlasCommandOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  // Before any computing: a folder that cannot be written is a usage error found at once.
  OutputDir out(opt.out_dir, opt.file, opt.overwrite);
  Progress progress(global.quiet);
  plan_atlas_progress(progress, {{"reading", 6.0}}, false);
  opt.atlas.chart.threads = opt.atlas.cluster.threads = usable_threads(opt.atlas.chart.threads);
  LoadedInput in = load_input(opt.file, opt.repair, progress);
  const AtlasResult made = made_atlas(in.repaired.mesh, opt.atlas, opt.file, progress, nullptr);
  report_refinement(made, in.report, opt.file, global.quiet);
  write_atlas(made, opt.atlas, in.report, opt.file, out, progress, start);
  return 0;
}

// The one-line summary on stdout and the files written.
void report_written(const chart::ChartSet& cs, const atlas::Atlas& packed, const atlas::Metrics& m,
                    double seconds, const std::filesystem::path& dir,
                    const std::vector<std::string>& written) {
  std::string files;
  for (const std::string& f : written) files += (files.empty() ? "" : ", ") + f;
  const std::string where = packed.textures.size() > 1
                                ? fmt::format("{} textures of up to {}x{}", packed.textures.size(),
                                              packed.width, packed.height)
                                : fmt::format("a {}x{} atlas", packed.width, packed.height);
  std::printf(
      "%zu charts in %s (gamma %.6g): SE %.3f (%.3f before optimization), PE "
      "%.3f, TE %.3f, max stretch %.3g, in %.2f s\nwrote %s/%s\n",
      cs.rectangles.size(), where.c_str(), cs.gamma, m.stretch_efficiency,
      cs.stats.stretch_embedded.efficiency, m.packing_efficiency, m.texture_efficiency,
      m.max_stretch, seconds, dir.string().c_str(), files.c_str());
}

// The preview, the geometry images and the GLB from one sampling of the surface and one baked
// texture over the single-texture atlas `single`.
void write_sampled_outputs(const chart::ChartSet& cs, const atlas::Atlas& single,
                           const AtlasOptions& options, const std::filesystem::path& dir,
                           Progress& progress, std::vector<std::string>& written) {
  progress.stage("sampling");
  atlas::GeometryImageOptions sampling;
  sampling.threads = options.chart.threads;
  sampling.normals = options.geometry_image;
  const atlas::GeometryImage geometry = atlas::sample_geometry(cs, single, sampling);
  const render::Image texture = atlas::bake_checker_texture(cs, single, geometry);
  progress.stage("drawing");
  render::write_png((dir / "preview.png").string(), atlas::preview_picture(cs, single, texture));
  progress.stage("writing");
  if (options.geometry_image) {
    io::write_geometry_exr((dir / "positions.exr").string(), geometry,
                           io::GeometryChannel::kPositions);
    io::write_geometry_exr((dir / "normals.exr").string(), geometry, io::GeometryChannel::kNormals);
    written.insert(written.end(), {"positions.exr", "normals.exr"});
  }
  if (options.glb) {
    io::write_glb((dir / "mesh.glb").string(), cs, single, texture);
    written.emplace_back("mesh.glb");
  }
}

// Triangles large against the charts are Phase II's weakest case (docs/chart.md): a 64-sided
// cylinder of one row of tall quads gets SE 0.006, 0.44 with --refine 0.25; a 32 × 16 UV sphere
// 0.61, 0.91. When SE is poor and the mesh is that coarse, stderr says so and what helps.
void warn_if_coarse(const Mesh& mesh, const cluster::ClusterOptions& options,
                    const atlas::Metrics& m, const std::string& name, bool refine_tried) {
  if (!(m.stretch_efficiency < 0.7) || !(options.max_chart_radius > 0.0) || mesh.empty()) return;
  const double longest = mesh::mean_longest_edge(mesh);
  const double radius = cluster::chart_radius(mesh, options);
  if (longest > 0.5 * radius)
    std::fprintf(stderr,
                 "rectatlas: warning: %s: SE %.3f: the triangles are large against the charts "
                 "(mean longest edge %.3g, chart radius %.3g); %s\n",
                 name.c_str(), m.stretch_efficiency, longest, radius,
                 refine_tried ? "bisecting their long edges did not help, a remeshing may"
                              : "--refine 0.25 bisects the long edges first");
}

// When --resolution could not be met as asked (chart::GammaChoice), or a chart is narrower than
// a texel and was widened to the minimum, stderr says so with the density used.
void warn_about_density(const chart::ChartSet& cs, const atlas::Atlas& packed,
                        const AtlasOptions& options, const std::string& name) {
  const chart::GammaChoice& g = cs.stats.gamma_choice;
  const int n = options.chart.resolution;
  if (g.resolution_raised)
    std::fprintf(stderr,
                 "rectatlas: warning: %s: --resolution %d is below what these %zu charts need "
                 "(every side at least a texel): the atlas is %lldx%lld at %.6g texels per "
                 "unit\n",
                 name.c_str(), n, cs.rectangles.size(), static_cast<long long>(packed.width),
                 static_cast<long long>(packed.height), cs.gamma);
  if (g.length_capped)
    std::fprintf(stderr,
                 "rectatlas: warning: %s: a chart would be longer than %d texels at the density "
                 "--resolution %d asks for, so it is lowered to %.6g texels per unit: the atlas "
                 "is %lldx%lld\n",
                 name.c_str(), n, n, cs.gamma, static_cast<long long>(packed.width),
                 static_cast<long long>(packed.height));
  const std::vector<Index>& thin = cs.stats.charts_widened;
  if (!thin.empty()) {
    const chart::ChartRectangle& r = cs.rectangles[thin.front()];
    std::fprintf(stderr,
                 "rectatlas: warning: %s: %zu chart%s narrower than half a texel at %.6g texels "
                 "per unit, widened to the minimum of one texel and sampled more densely across "
                 "than along (chart %u: %lldx%lld texels)\n",
                 name.c_str(), thin.size(), thin.size() == 1 ? " is" : "s are", cs.gamma,
                 thin.front(), static_cast<long long>(r.width), static_cast<long long>(r.height));
  }
}

void write_atlas(const AtlasResult& made, const AtlasOptions& options,
                 const nlohmann::json& input_report, const std::string& name, OutputDir& out,
                 Progress& progress, mesh::Stopwatch start) {
  const chart::ChartSet& cs = made.charts;
  const atlas::Atlas& packed = made.atlas;
  const atlas::Metrics& m = made.metrics;
  warn_about_density(cs, packed, options, name);
  // A widened chart's SE says nothing about the triangles' size.
  if (cs.stats.charts_widened.empty())
    warn_if_coarse(made.mesh, options.cluster, m, name,
                   made.refine.compared || made.refine.refined);
  // The preview, the geometry images and the GLB share one texture over one atlas: a per-chart
  // packing is laid out side by side for them.
  const atlas::Atlas single = atlas::side_by_side(packed);
  const bool sampled = options.geometry_image || options.glb;
  if (sampled && std::max(single.width, single.height) > atlas::kMaxTextureSide)
    throw UsageError(fmt::format(
        "{}: --geometry-image and --glb take atlases of at most {} pixels a side, this one is "
        "{}x{}; lower --resolution",
        name, atlas::kMaxTextureSide, single.width, single.height));

  progress.stage("writing");
  const std::filesystem::path dir = out.path();
  std::vector<std::string> written = {"mesh.obj", "atlas.json", "atlas.png", "stretch.png",
                                      "preview.png"};
  // mesh.obj and the two layout pictures depend on nothing else written here: they are made
  // beside atlas.json's content and the preview (and the sampled outputs), within --threads. The
  // pictures lay a per-chart packing out as `single` does; given it, they do not pack again.
  nlohmann::json report;
  mesh::in_arena(options.chart.threads, [&] {
    tbb::task_group side;
    side.run([&] {
      write_charts_obj(
          (dir / "mesh.obj").string(), cs.mesh, cs.clustering.face_cluster, cs.rectangles.size(),
          atlas::atlas_uv(cs, packed),
          fmt::format(
              "rectatlas atlas of {}: {} charts in {}; vt = ((X+0.5)/W, (Y+0.5)/H) with (X, Y) = "
              "(x+i, y+j), or (x+h-j, y+i) for a rotated chart, W x H its texture (atlas.json)",
              name, cs.rectangles.size(),
              packed.textures.size() > 1
                  ? fmt::format("{} textures", packed.textures.size())
                  : fmt::format("{}x{} texels", packed.width, packed.height)));
    });
    side.run([&] {
      render::write_png((dir / "atlas.png").string(), atlas::layout_picture(cs, single));
    });
    side.run([&] {
      render::write_png((dir / "stretch.png").string(), atlas::stretch_picture(cs, single));
    });
    std::exception_ptr failure;
    try {
      report = atlas_json(cs, packed, m, options);
      report["input"] = input_report;
      progress.stage("drawing");
      if (sampled)
        write_sampled_outputs(cs, single, options, dir, progress, written);
      else
        render::write_png((dir / "preview.png").string(), atlas::preview_picture(cs, single));
    } catch (...) {
      failure = std::current_exception();
    }
    side.wait();  // rethrows a failure of the side tasks
    if (failure) std::rethrow_exception(failure);
  });
  // Written last, so that its time and peak memory take in the pictures and the other files.
  report["seconds"] = {{"cluster", made.seconds_cluster},
                       {"parameterize", cs.stats.seconds_total},
                       {"parameterize_borders", cs.stats.seconds_borders},
                       {"parameterize_embedding", cs.stats.seconds_embedding},
                       {"parameterize_optimization", cs.stats.seconds_optimization},
                       {"pack", packed.seconds},
                       {"total", start.seconds()}};
  report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  write_text_file((dir / "atlas.json").string(), report.dump(2) + "\n");
  out.finish();
  progress.done();
  report_written(cs, packed, m, start.seconds(), out.folder(), written);
}

}  // namespace

void plan_atlas_progress(Progress& progress, std::vector<PlannedStage> before,
                         bool clusters_written) {
  // Seconds of `rectatlas demo --triangles 1000000` (BENCHMARKS.md, "Scaling"), rounded.
  before.push_back({"clustering", 55.0});
  if (clusters_written) before.push_back({"writing", 3.0});
  for (PlannedStage s : std::initializer_list<PlannedStage>{{"fairing borders", 1.0},
                                                            {"placing corners", 2.0},
                                                            {"embedding charts", 14.0},
                                                            {"optimizing stretch", 8.0},
                                                            {"packing", 1.0},
                                                            {"writing", 6.0},
                                                            {"drawing", 3.0},
                                                            {"sampling", 2.0},
                                                            {"drawing", 2.0},
                                                            {"writing", 1.0}})
    before.push_back(s);
  progress.plan(std::move(before));
}

void atlas_and_write(const Mesh& mesh, const AtlasOptions& options,
                     const nlohmann::json& input_report, const std::string& name, OutputDir& out,
                     Progress& progress, const cluster::Clustering* clustered) {
  const mesh::Stopwatch start;
  write_atlas(made_atlas(mesh, options, name, progress, clustered), options, input_report, name,
              out, progress, start);
}

void add_atlas_options(CLI::App& cmd, AtlasOptions& o) {
  cmd.add_flag("--geometry-image", o.geometry_image,
               "Also write the geometry images DIR/positions.exr and DIR/normals.exr");
  cmd.add_flag("--glb", o.glb, "Also write DIR/mesh.glb, the mesh textured through the atlas");
  add_cluster_options(cmd, o.cluster);
  auto* res = cmd.add_option("--resolution", o.chart.resolution,
                             "Choose γ so that the packed atlas is about N x N texels")
                  ->check(CLI::Range(2, 65536))
                  ->capture_default_str();
  cmd.add_option("--texels-per-unit", o.chart.texels_per_unit,
                 "γ: texels per unit of 3D arc length (overrides --resolution)")
      ->check(CLI::PositiveNumber)
      ->excludes(res);
  cmd.add_option("--fair-turn", o.chart.fair_min_turn_degrees,
                 "Cut a zigzag border vertex whose chart wedge spans less than 180 minus this "
                 "(degrees) off along the chord between its border edges' midpoints")
      ->check(CLI::Range(0.0, 179.0))
      ->capture_default_str();
  cmd.add_flag("!--no-fair-borders", o.chart.fair_borders,
               "Keep the Phase I borders as they are (no border fairing before §5)");
  cmd.add_option("--relaxation", o.chart.embedding.relaxation_iterations,
                 "Stretch relaxation re-solves (Yoshizawa et al. 2004), 0 for none")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  cmd.add_option("--corner-candidates", o.chart.corners.lower_left_candidates,
                 "Lower-left corners the corner search tries per chart, 0 for §5.2's rule alone")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  cmd.add_option("--width-search", o.chart.corners.width_search,
                 "Widths the corner search tries either side of §5.2's w, in texels")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd.add_option("--sweeps", o.chart.optimization.sweeps,
                 "Sweeps of the per-vertex stretch optimization (§5.4), 0 for none")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  cmd.add_option("--gutter", o.pack.gutter,
                 "Empty texels between packed charts and around the texture's edge")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd.add_flag("--square", o.pack.square, "Pack into a square atlas (W = H)");
  cmd.add_flag("--power-of-two", o.pack.power_of_two,
               "Atlas sides (or texture sides) are powers of two");
  cmd.add_flag_callback(
      "--no-rotation", [&o] { o.pack.allow_rotation = false; },
      "Never turn a chart a quarter turn");
  cmd.add_option("--max-aspect", o.pack.max_aspect,
                 "Without --square: the atlas's longer side is at most this times the shorter")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd.add_flag("--per-chart-textures", o.pack.per_chart,
               "One texture per chart instead of one atlas (atlas.json \"textures\")");
  // One thread count for every stage.
  cmd.add_option_function<int>(
         "--threads", [&o](int n) { o.chart.threads = o.cluster.threads = n; },
         "Worker threads, 0 for all cores; more than the cores are cut down to them")
      ->check(CLI::Range(0, 1024))
      ->default_str("0");
}

std::function<int()> add_atlas_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<AtlasCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "atlas", "Cluster, parameterize (paper §4–5) and pack: DIR/mesh.obj, atlas.json, pictures");
  cmd->add_option("file", opt->file, "Mesh file (OBJ, PLY, OFF, STL)")->required();
  cmd->add_option("-o,--out", opt->out_dir, "Output folder")->required();
  add_atlas_options(*cmd, opt->atlas);
  add_refine_option(
      *cmd, opt->atlas.refine,
      fmt::format("auto: when the faces' mean longest edge is above {} x the chart radius, make "
                  "the atlas both with R = {} and without, and keep the one of higher TE",
                  kCoarseRatio, kAutoRefineRatio));
  add_repair_options(*cmd, opt->repair);
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_atlas(*opt, global); };
}

}  // namespace rectatlas::cli
