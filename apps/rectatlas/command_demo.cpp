#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/refine.h>
#include <rectatlas/mesh/shapes.h>

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "mesh_report.h"
#include "output_dir.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

struct DemoOptions {
  std::string shape = "creature";
  std::size_t triangles = 50000;
  int subdivide = 0;
  std::string out_dir = "out/demo";
  AtlasOptions atlas;
  bool overwrite = false;
};

int run_demo(DemoOptions& opt, const GlobalOptions& global) {
  const auto shape = shapes::shape_from_name(opt.shape);
  if (!shape) {
    std::string names;
    for (shapes::Shape s : shapes::all_shapes())
      names += (names.empty() ? "" : ", ") + std::string(shapes::shape_name(s));
    throw UsageError(fmt::format("unknown shape '{}' (choose from {})", opt.shape, names));
  }
  OutputDir out(opt.out_dir, "", opt.overwrite);
  Progress progress(global.quiet);
  plan_atlas_progress(progress, {{"building", 2.0}, {"measuring", 1.0}, {"writing", 3.0}}, true);
  opt.atlas.chart.threads = opt.atlas.cluster.threads = usable_threads(opt.atlas.chart.threads);
  progress.stage("building " + opt.shape);
  Mesh mesh = shapes::make_shape(*shape, opt.triangles);
  for (int i = 0; i < opt.subdivide; ++i) mesh = mesh::subdivide_midpoint(mesh);
  nlohmann::json seconds;
  seconds["build"] = progress.stage("measuring");
  nlohmann::json report = mesh_report(mesh, nullptr);
  seconds["measure"] = progress.stage("writing");

  // Written into the working folder, named as it will be once the run is done.
  const std::string obj = (out.folder() / (opt.shape + ".obj")).string();
  io::ObjWriteOptions write;
  write.header_comment = fmt::format(
      "rectatlas built-in shape '{}', {} triangles{}", opt.shape, mesh.num_faces(),
      opt.subdivide > 0
          ? fmt::format(" ({} midpoint subdivisions of {})", opt.subdivide, opt.triangles)
          : "");
  io::write_obj((out.path() / (opt.shape + ".obj")).string(), mesh, write);
  seconds["write"] = progress.done();
  report["file"] = obj;
  report["shape"] = opt.shape;
  report["seconds"] = seconds;
  std::fputs(format_report(report).c_str(), stdout);
  std::printf("wrote %s\n", obj.c_str());
  const cluster::Clustering clusters =
      cluster_and_write(mesh, opt.atlas.cluster, report, obj, out, progress);
  atlas_and_write(mesh, opt.atlas, report, obj, out, progress, &clusters);
  return 0;
}

}  // namespace

std::function<int()> add_demo_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run cluster and atlas on a built-in procedural mesh, writing everything to a folder");
  cmd->add_option("--shape", opt->shape, "Built-in shape: creature, torus or terrain")
      ->capture_default_str();
  cmd->add_option("--triangles", opt->triangles, "About this many triangles (1000 to 2000000)")
      ->check(CLI::Range(std::size_t{1000}, std::size_t{2000000}))
      ->capture_default_str();
  cmd->add_option("--subdivide", opt->subdivide,
                  "Then split every triangle in four at its edge midpoints this many times (the "
                  "same surface, 4^K times the triangles)")
      ->check(CLI::Range(0, 3))
      ->capture_default_str();
  cmd->add_option("-o,--out", opt->out_dir, "Output folder")->capture_default_str();
  add_atlas_options(*cmd, opt->atlas);
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_demo(*opt, global); };
}

}  // namespace rectatlas::cli
