#include "pde_input.h"

#include <rectatlas/atlas/texture.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "atlas_folder.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

// The mean length of the faces' edges (an interior edge counted once per face).
double mean_edge_length(const Mesh& mesh) {
  double sum = 0.0;
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    for (int e = 0; e < 3; ++e) sum += (mesh.position(v[(e + 1) % 3]) - mesh.position(v[e])).norm();
  }
  return mesh.num_faces() > 0 ? sum / (3.0 * static_cast<double>(mesh.num_faces())) : 0.0;
}

}  // namespace

void add_pde_input_options(CLI::App& cmd, PdeInputOptions& o) {
  cmd.add_option("input", o.path,
                 "Mesh file (OBJ, PLY, OFF, STL), or an atlas folder written by 'rectatlas atlas'")
      ->required();
  add_atlas_options(cmd, o.atlas);
  // The pde commands write their own images and GLB: atlas's --geometry-image and --glb are not
  // theirs.
  for (const char* name : {"--geometry-image", "--glb"}) cmd.remove_option(cmd.get_option(name));
  add_refine_option(cmd, o.atlas.refine);
  add_repair_options(cmd, o.repair);
}

CLI::App* add_pde_command(CLI::App& app, const std::string& name, const std::string& description,
                          PdeInputOptions& input, std::string& out_dir) {
  CLI::App* cmd = app.add_subcommand(name, description);
  add_pde_input_options(*cmd, input);
  cmd->add_option("-o,--out", out_dir, "Output folder")->required();
  return cmd;
}

PdeInput load_pde_input(const PdeInputOptions& o, Progress& progress) {
  const mesh::Stopwatch start;
  PdeInput in;
  if (std::filesystem::is_directory(o.path)) {
    progress.stage("reading the atlas");
    AtlasFolder folder = read_atlas_folder(o.path);
    in.charts = std::move(folder.charts);
    in.atlas = atlas::side_by_side(folder.atlas);
    in.input_vertices = folder.input_vertices;
    in.input_mesh = in.charts.mesh;
    in.file_vertex.resize(in.charts.mesh.num_vertices());
    std::iota(in.file_vertex.begin(), in.file_vertex.end(), Index{0});
    in.file_vertices = in.charts.mesh.num_vertices();
    in.report = {{"file", o.path}, {"kind", "atlas folder"}};
    if (folder.report.contains("metrics")) in.report["atlas_metrics"] = folder.report["metrics"];
  } else {
    LoadedInput loaded = load_input(o.path, o.repair, progress);
    AtlasOptions options = o.atlas;
    if (o.texels_per_mean_edge > 0.0) {
      const double edge = mean_edge_length(loaded.repaired.mesh);
      if (edge > 0.0) options.chart.texels_per_unit = o.texels_per_mean_edge / edge;
    }
    options.chart.threads = options.cluster.threads = usable_threads(options.chart.threads);
    options.cluster.progress = clustering_progress(progress);
    options.chart.progress = [&](const std::string& stage) { progress.stage(stage); };
    options.progress = options.chart.progress;
    progress.stage("clustering");
    AtlasResult made;
    try {
      made = make_atlas(loaded.repaired.mesh, options);
    } catch (const MethodError& e) {
      throw MethodError(o.path + ": " + e.what());
    }
    in.input_vertices = loaded.repaired.mesh.num_vertices();
    in.file_vertex = loaded.repaired.source_vertex;
    in.file_vertices = loaded.repaired.report.input.vertices;
    in.input_mesh = std::move(loaded.repaired.mesh);
    in.charts = std::move(made.charts);
    in.atlas = atlas::side_by_side(made.atlas);
    in.report = loaded.report;
    in.report["kind"] = "mesh";
    in.report["atlas_metrics"] = {{"charts", in.charts.rectangles.size()},
                                  {"stretch_efficiency", made.metrics.stretch_efficiency},
                                  {"packing_efficiency", made.metrics.packing_efficiency},
                                  {"texture_efficiency", made.metrics.texture_efficiency},
                                  {"width", in.atlas.width},
                                  {"height", in.atlas.height}};
  }
  in.seconds = start.seconds();
  return in;
}

void require_atlas_image_fits(const PdeInput& in, const std::string& path, const char* what) {
  if (std::max(in.atlas.width, in.atlas.height) > atlas::kMaxTextureSide)
    throw UsageError(
        fmt::format("{}: the atlas is {}x{}, above the {} pixels a side {}; lower "
                    "--resolution",
                    path, in.atlas.width, in.atlas.height, atlas::kMaxTextureSide, what));
}

}  // namespace rectatlas::cli
