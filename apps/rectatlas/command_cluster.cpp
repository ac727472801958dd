#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/refine.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/render/render.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "atlas_report.h"
#include "commands.h"
#include "mesh_report.h"
#include "output_dir.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

struct ClusterCommandOptions {
  std::string file;
  std::string out_dir;
  cluster::ClusterOptions cluster;
  mesh::RepairOptions repair;
  double refine = 0.0;
  bool overwrite = false;
};

// Everything in clusters.json but "seconds", "memory" and "input", which come last.
nlohmann::json cluster_json(const cluster::Clustering& c, const cluster::ClusterOptions& o) {
  nlohmann::json j;
  j["format"] = "rectatlas-clusters";
  j["version"] = 1;
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> rect;
  for (std::size_t k = 0; k < c.clusters.size(); ++k) {
    const cluster::Cluster& cl = c.clusters[k];
    rect.push_back(cl.rectangularity);
    list.push_back({{"id", k},
                    {"faces", cl.faces.size()},
                    {"area", cl.area},
                    {"centre_face", cl.frame.centre_face.idx()},
                    {"theta", cl.frame.theta},
                    {"aspect", {cl.frame.aspect.x(), cl.frame.aspect.y()}},
                    {"extent", {cl.extent.x(), cl.extent.y()}},
                    {"max_stretch", cl.max_distortion},
                    {"rectangularity", cl.rectangularity}});
  }
  std::sort(rect.begin(), rect.end());
  std::size_t seams = 0;
  for (auto s : c.edge_seam) seams += s;
  j["clusters"] = list;
  const cluster::ClusterStats& s = c.stats;
  j["totals"] = {{"clusters", c.clusters.size()},
                 {"faces", c.face_cluster.size()},
                 {"iterations", s.iterations},
                 {"seeds", s.seeds_added},
                 {"seam_edges", seams},
                 {"unassigned_fraction_before_final", s.unassigned_fraction_before_final},
                 {"faces_in_final_growth", s.faces_in_final_growth},
                 {"borders_straightened", s.borders_straightened},
                 {"faces_straightened", s.faces_straightened},
                 {"junctions_moved", s.junctions_moved},
                 {"faces_moved_at_junctions", s.faces_moved_at_junctions},
                 {"clusters_merged", s.clusters_merged},
                 {"faces_smoothed", s.faces_smoothed},
                 {"median_rectangularity", rect.empty() ? 0.0 : rect[rect.size() / 2]}};
  j["options"] = {{"stretch_bound", o.criteria.stretch_bound},
                  {"smoothness_angle", o.criteria.smoothness_angle},
                  {"retry_smoothness_angle", o.criteria.retry_smoothness_angle},
                  {"feature_angle", o.criteria.feature_angle},
                  {"min_crease_length", o.criteria.min_crease_length},
                  {"max_chart_radius", o.max_chart_radius},
                  {"seam_fallback", o.seam_fallback},
                  {"straighten_borders", o.borders.straighten_borders},
                  {"junction_passes", o.borders.junction_passes},
                  {"merge_below", o.borders.merge_below},
                  {"lattice_seeds", o.seeding.lattice_seeds},
                  {"field_smoothing", o.seeding.field_smoothing},
                  {"split_growth", o.kmeans.split_growth},
                  {"max_unassigned_fraction", o.seeding.max_unassigned_fraction},
                  {"max_gap_fraction", o.seeding.max_gap_fraction},
                  {"min_seed_gap_fraction", o.seeding.min_seed_gap_fraction},
                  {"settle_iterations", o.kmeans.settle_iterations},
                  {"max_iterations", o.kmeans.max_iterations}};
  return j;
}

int run_cluster(ClusterCommandOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  // Before any computing: a folder that cannot be written is a usage error found at once.
  OutputDir out(opt.out_dir, opt.file, opt.overwrite);
  Progress progress(global.quiet);
  opt.cluster.threads = usable_threads(opt.cluster.threads);
  LoadedInput in = load_input(opt.file, opt.repair, progress);
  refine_input(in, opt.refine, opt.cluster, global.quiet);
  cluster_and_write(in.repaired.mesh, opt.cluster, in.report, opt.file, out, progress, start);
  out.finish();
  return 0;
}

}  // namespace

LoadedInput load_input(const std::string& file, const mesh::RepairOptions& repair,
                       Progress& progress) {
  progress.stage("reading " + file);
  LoadedInput in{io::read_mesh(file, {}, repair), {}};
  in.report = mesh_report(in.repaired.mesh, &in.repaired.report);
  in.report["file"] = file;
  // Notes, not progress: they say what the mesh the results describe differs from, so -q keeps
  // them. The reader's notes each get a line; the repairs share one.
  const mesh::RepairReport& repairs = in.repaired.report;
  std::string repaired;
  for (std::size_t i = 0; i < repairs.warnings.size(); ++i) {
    if (i < repairs.read_warnings.size()) {
      std::fprintf(stderr, "rectatlas: warning: %s: %s\n", file.c_str(),
                   repairs.warnings[i].c_str());
    } else {
      repaired += (repaired.empty() ? "" : "; ") + repairs.warnings[i];
    }
  }
  if (!repaired.empty())
    std::fprintf(stderr, "rectatlas: note: %s: repaired: %s\n", file.c_str(), repaired.c_str());
  const std::size_t faces = in.repaired.mesh.num_faces();
  const auto components = in.report["components"].get<std::size_t>();
  if (!repair.weld_vertices && faces >= 16 && 4 * components >= faces) {
    const std::string warning = fmt::format(
        "{} components for {} faces: if this is an unwelded triangle soup, --weld 0 merges "
        "identical positions",
        components, faces);
    in.report["warnings"].push_back(warning);
    std::fprintf(stderr, "rectatlas: warning: %s: %s\n", file.c_str(), warning.c_str());
  }
  return in;
}

void refine_input(LoadedInput& in, double refine, const cluster::ClusterOptions& options,
                  bool quiet) {
  if (!(refine > 0.0)) return;
  Mesh& mesh = in.repaired.mesh;
  const double max_edge = refine * cluster::chart_radius(mesh, options);
  const std::size_t faces = mesh.num_faces();
  const mesh::RefineResult r = mesh::bisect_long_edges(
      mesh, {.max_length = max_edge, .max_faces = mesh::refine_face_budget(faces)});
  in.report["refined"] = refinement_json(max_edge, r, faces, mesh.num_faces());
  note_if_refinement_stopped(in.report["file"].get<std::string>(), max_edge, r, mesh.num_faces(),
                             quiet);
}

nlohmann::json refinement_json(double max_edge, const mesh::RefineResult& split,
                               std::size_t faces_before, std::size_t faces) {
  return {{"max_edge", max_edge},
          {"edges_split", split.edges_split},
          {"edges_flipped", split.edges_flipped},
          {"stopped_at_face_limit", split.stopped},
          {"longest_edge_left", split.stopped ? split.longest_left : 0.0},
          {"faces_before", faces_before},
          {"faces", faces}};
}

void note_if_refinement_stopped(const std::string& name, double max_edge,
                                const mesh::RefineResult& split, std::size_t faces, bool quiet) {
  if (!split.stopped || quiet) return;
  std::fprintf(stderr,
               "rectatlas: note: %s: the refinement stopped at %zu faces, its limit (%zu times "
               "the input's, at least %zu), with edges up to %.3g long left (%.3g asked for)\n",
               name.c_str(), faces, mesh::kRefineGrowth, mesh::kRefineFloor, split.longest_left,
               max_edge);
}

void add_refine_option(CLI::App& cmd, double& refine, const std::string& auto_help) {
  const bool with_auto = !auto_help.empty();
  const auto ratio = [with_auto](const std::string& r, double& x) {
    if (with_auto && r == "auto") {
      x = kAutoRefine;
      return true;
    }
    return CLI::detail::lexical_cast(r, x) && x >= 0.0 && x <= 100.0;
  };
  cmd.add_option_function<std::string>(
         "--refine", [&refine, ratio](const std::string& r) { ratio(r, refine); },
         "Before clustering, bisect every edge longer than R x the chart radius, longest first "
         "(for coarse meshes: 0.25 is a good start); 0 keeps the mesh" +
             (with_auto ? ". " + auto_help : std::string()))
      ->check(CLI::Validator(
          [ratio, with_auto](const std::string& r) {
            double x = 0.0;
            if (ratio(r, x)) return std::string();
            return (with_auto ? "expected auto or a number in [0, 100], got "
                              : "expected a number in [0, 100] (auto is atlas's), got ") +
                   r;
          },
          with_auto ? "auto|R" : "R", with_auto ? "auto or R" : "R"))
      ->default_str(refine == kAutoRefine ? "auto" : fmt::format("{}", refine));
}

void add_repair_options(CLI::App& cmd, mesh::RepairOptions& repair) {
  cmd.add_flag("--strict", repair.strict,
               "Reject (exit 3) any repair that changes the surface: removed faces (repeated "
               "vertex, zero area, duplicate), polygons only a fan covers, non-manifold splits, "
               "re-orientation; triangulating polygons, --weld and dropping unreferenced vertices "
               "are still done");
  cmd.add_option_function<double>(
         "--weld",
         [&repair](double tolerance) {
           repair.weld_vertices = true;
           repair.weld_tolerance = tolerance;
         },
         "Weld vertices closer than this fraction of the bounding-box diagonal (0: identical "
         "positions only)")
      ->check(CLI::Range(0.0, 1.0));
}

std::function<bool(int, std::size_t, double)> clustering_progress(Progress& progress) {
  return [&progress](int it, std::size_t clusters, double unassigned) {
    // The iterations take about 40% of the clustering and mostly stop by the fifth; the border
    // edits after them the rest (issue 27's profile).
    progress.stage(fmt::format("clustering: iteration {}, {} clusters, {:.1f}% unassigned", it + 1,
                               clusters, 100.0 * unassigned),
                   0.4 * (1.0 - std::pow(0.6, it + 1)));
    return true;
  };
}

cluster::Clustering checked_clustering(const Mesh& mesh, cluster::ClusterOptions options,
                                       Progress& progress) {
  progress.stage("clustering");
  options.progress = clustering_progress(progress);
  cluster::Clustering result = cluster::cluster(mesh, options);
  if (const std::string problem = cluster::check_clustering(mesh, result); !problem.empty())
    throw MethodError("clustering is invalid: " + problem);
  return result;
}

cluster::Clustering cluster_and_write(const Mesh& mesh, const cluster::ClusterOptions& options,
                                      const nlohmann::json& input_report, const std::string& name,
                                      OutputDir& out, Progress& progress, mesh::Stopwatch start) {
  cluster::Clustering result = checked_clustering(mesh, options, progress);
  // OutputDir's working folder, made before the clustering: finish() moves the files in.
  const std::filesystem::path& dir = out.path();

  progress.stage("writing");
  write_charts_obj((dir / "clusters.obj").string(), mesh, result.face_cluster,
                   result.clusters.size(), result.corner_uv,
                   fmt::format("rectatlas clusters of {}: {} charts; vt = each chart's flattening "
                               "in its frame (surface units)",
                               name, result.clusters.size()));

  std::vector<Eigen::Vector3f> palette = render::distinct_colors(result.clusters.size());
  std::vector<Eigen::Vector3f> colors(mesh.num_faces());
  for (Face f : mesh.faces()) colors[f.idx()] = palette[result.face_cluster[f.idx()]];
  std::vector<render::Image> views;
  for (const render::View& v : render::default_views(2))
    views.push_back(render::render_face_colors(mesh, colors, v));
  render::write_png((dir / "charts.png").string(), render::hconcat(views));

  // Written last, so that its time (from the start of the run, reading included) and peak
  // memory take in the pictures and the other files, as atlas.json's do.
  nlohmann::json report = cluster_json(result, options);
  report["input"] = input_report;
  const cluster::ClusterStats& s = result.stats;
  report["seconds"] = {{"seeding", s.seconds_seeding},     {"growth", s.seconds_growth},
                       {"realign", s.seconds_realign},     {"field", s.seconds_field},
                       {"final_growth", s.seconds_final},  {"straighten", s.seconds_straighten},
                       {"junctions", s.seconds_junctions}, {"merge", s.seconds_merge},
                       {"clustering", s.seconds_total},    {"total", start.seconds()}};
  report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  write_text_file((dir / "clusters.json").string(), report.dump(2) + "\n");
  progress.done();

  std::printf(
      "%zu clusters (%d iterations, %.2f%% unassigned before the final growth, median "
      "rectangularity %.3f) in %.2f s\nwrote %s/clusters.obj, clusters.json, charts.png\n",
      result.clusters.size(), result.stats.iterations,
      100.0 * result.stats.unassigned_fraction_before_final,
      report["totals"]["median_rectangularity"].get<double>(), result.stats.seconds_total,
      out.folder().string().c_str());
  return result;
}

void add_cluster_options(CLI::App& cmd, cluster::ClusterOptions& c) {
  cmd.add_option("--stretch-bound", c.criteria.stretch_bound,
                 "Largest distortion max(Γ, 1/γ) a face may have when it joins a cluster")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd.add_option("--smoothness-angle", c.criteria.smoothness_angle,
                 "Boundary smoothness angle α of §4.3, degrees")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd.add_option("--retry-smoothness-angle", c.criteria.retry_smoothness_angle,
                 "The same angle in the retry of the frontier before the final growth")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd.add_option("--feature-angle", c.criteria.feature_angle,
                 "Dihedral angle (degrees) above which an edge is a crease clusters never cross")
      ->check(CLI::Range(1.0, 180.0))
      ->capture_default_str();
  cmd.add_option("--min-crease", c.criteria.min_crease_length,
                 "Shortest crease line that counts, as a multiple of the chart radius; 0 keeps "
                 "every sharp edge")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd.add_option("--chart-size", c.max_chart_radius,
                 "Chart-size hint: largest cluster radius as a fraction of sqrt(area); smaller "
                 "gives more charts, 0 lets distortion alone decide")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd.add_option("--max-iterations", c.kmeans.max_iterations, "Cap on growth iterations")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd.add_flag(
      "--seam-fallback", c.seam_fallback,
      "Let faces join through seams: a face that fails as case 2 joins as case 1, and the final "
      "growth attaches leftovers that way (the paper's rule)");
  cmd.add_flag("!--no-straighten", c.borders.straighten_borders,
               "Keep the borders the growth drew instead of shortest paths between their ends");
  cmd.add_option("--junction-passes", c.borders.junction_passes,
                 "Passes that move junctions of three clusters to where the three are closer to "
                 "rectangles; 0 for none")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  cmd.add_option("--merge-below", c.borders.merge_below,
                 "Merge clusters smaller than this fraction of the median cluster into a "
                 "neighbour; 0 for none")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd.add_flag("--lattice-seeds", c.seeding.lattice_seeds,
               "Seed the clusters on a lattice along a cross field: fewer, more grid-like "
               "charts (better on CAD-like and smooth meshes, not on every scan)");
  cmd.add_option("--field-smoothing", c.seeding.field_smoothing,
                 "With --lattice-seeds: the cross field follows the curvature over this multiple "
                 "of the chart radius and is smooth below it")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_flag(
      "!--no-split-growth", c.kmeans.split_growth,
      "Regrow all clusters in one growth per iteration instead of two halves side by side");
}

std::function<int()> add_cluster_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<ClusterCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "cluster", "Phase I (paper §4): cut the mesh into quasi-rectangular clusters");
  cmd->add_option("file", opt->file, "Mesh file (OBJ, PLY, OFF, STL)")->required();
  cmd->add_option("-o,--out", opt->out_dir, "Output folder")->required();
  add_cluster_options(*cmd, opt->cluster);
  cmd->add_option("--threads", opt->cluster.threads,
                  "Worker threads, 0 for all cores; more than the cores are cut down to them")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  add_refine_option(*cmd, opt->refine);
  add_repair_options(*cmd, opt->repair);
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_cluster(*opt, global); };
}

}  // namespace rectatlas::cli
