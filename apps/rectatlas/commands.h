#pragma once
// The subcommands of the rectatlas tool. Each returns the process exit code (docs/architecture.md)
// and may throw rectatlas exceptions, which main() turns into one line on stderr and an exit code.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/refine.h>
#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

#include <functional>
#include <string>
#include <vector>

#include "progress.h"

namespace rectatlas::cli {

class OutputDir;

struct GlobalOptions {
  bool quiet = false;
};

//! Adds `info` to the app; the returned function runs it once parsing succeeded.
std::function<int()> add_info_command(CLI::App& app, const GlobalOptions& global);
//! Adds `cluster` (Phase I).
std::function<int()> add_cluster_command(CLI::App& app, const GlobalOptions& global);
//! The input mesh after reading and repair, with its `mesh_report` (and "file").
struct LoadedInput {
  mesh::RepairResult repaired;
  nlohmann::json report;
};
//! Reads and repairs `file`. A mesh of many components for its faces (at least a quarter as
//! many, 16 faces or more) and no welding asked for gets a warning on stderr and in the report:
//! an unwelded triangle soup (every face its own vertices) makes every face a chart.
LoadedInput load_input(const std::string& file, const mesh::RepairOptions& repair,
                       Progress& progress);
//! Adds --strict and --weld TOL (fills repair.strict, weld_vertices, weld_tolerance).
void add_repair_options(CLI::App& cmd, mesh::RepairOptions& repair);
//! With refine > 0, bisects every edge of the input longer than refine × the chart radius
//! (options.max_chart_radius × sqrt(area), or the default fraction without a cap), within
//! mesh::refine_face_budget() faces, records it in the report under "refined", and notes on
//! stderr when the budget stopped it (unless quiet). \throws UsageError as
//! mesh::bisect_long_edges().
void refine_input(LoadedInput& in, double refine, const cluster::ClusterOptions& options,
                  bool quiet);
//! The report's "refined": the bisection's edge length and what it did.
nlohmann::json refinement_json(double max_edge, const mesh::RefineResult& split,
                               std::size_t faces_before, std::size_t faces);
//! The note on stderr for a refinement that stopped at its face budget (none when quiet).
void note_if_refinement_stopped(const std::string& name, double max_edge,
                                const mesh::RefineResult& split, std::size_t faces, bool quiet);
//! Adds --refine R (see refine_input()); with `auto_help`, also --refine auto, which sets
//! rectatlas::kAutoRefine and is explained by that text.
void add_refine_option(CLI::App& cmd, double& refine, const std::string& auto_help = {});
//! ClusterOptions::progress that shows each iteration as a stage of `progress`.
std::function<bool(int, std::size_t, double)> clustering_progress(Progress& progress);
//! Phase I with progress on stderr. \throws MethodError when check_clustering() fails.
cluster::Clustering checked_clustering(const Mesh& mesh, cluster::ClusterOptions options,
                                       Progress& progress);
//! Adds the Phase I options (--stretch-bound, --chart-size, ...) to a subcommand.
void add_cluster_options(CLI::App& cmd, cluster::ClusterOptions& options);
//! Everything `atlas` runs with: rectatlas::make_atlas()'s options and the extra outputs.
struct AtlasOptions : rectatlas::AtlasOptions {
  bool geometry_image = false;  //!< also write DIR/positions.exr and DIR/normals.exr
  bool glb = false;             //!< also write DIR/mesh.glb (glTF 2.0 binary, textured)
};
//! Adds the Phase I, Phase II and packing options to a subcommand.
void add_atlas_options(CLI::App& cmd, AtlasOptions& options);
//! Clusters, parameterizes and packs a mesh, checks the invariants and writes DIR/mesh.obj,
//! atlas.json, atlas.png, stretch.png and preview.png (the output contract, docs/atlas.md).
//! `clustered`, when given, is used instead of clustering again (with options.cluster).
//! \throws MethodError when a stage fails or an invariant does not hold.
void atlas_and_write(const Mesh& mesh, const AtlasOptions& options,
                     const nlohmann::json& input_report, const std::string& name, OutputDir& out,
                     Progress& progress, const cluster::Clustering* clustered = nullptr);
//! Plans the progress bar of a run that ends in atlas_and_write(): `before`, its stages up to the
//! clustering, then the clustering (written on its own by cluster_and_write() when
//! `clusters_written`) and the atlas's stages, with their shares of the time as the 1M-triangle
//! creature took them.
void plan_atlas_progress(Progress& progress, std::vector<PlannedStage> before,
                         bool clusters_written);
//! Adds `atlas` (Phase I, Phase II, packing and the output contract of docs/atlas.md).
std::function<int()> add_atlas_command(CLI::App& app, const GlobalOptions& global);
//! Runs Phase I on a mesh and writes DIR/clusters.obj, charts.png and, last, clusters.json (with
//! `input_report` under "input", and the seconds since `start` and the peak memory so far);
//! prints a summary line. \throws MethodError if the result is invalid.
cluster::Clustering cluster_and_write(const Mesh& mesh, const cluster::ClusterOptions& options,
                                      const nlohmann::json& input_report, const std::string& name,
                                      OutputDir& out, Progress& progress,
                                      mesh::Stopwatch start = {});
//! Adds `reaction-diffusion` (paper §7, texture synthesis on the chart grids).
std::function<int()> add_reaction_diffusion_command(CLI::App& app, const GlobalOptions& global);
//! Adds `geodesics` (fast marching on the chart grids, paper §7).
std::function<int()> add_geodesics_command(CLI::App& app, const GlobalOptions& global);
//! Adds `quad-mesh` (the atlas's quad mesh and its Catmull–Clark refinement, paper §7).
std::function<int()> add_quad_mesh_command(CLI::App& app, const GlobalOptions& global);
//! Adds `smooth` (bilateral smoothing of the geometry image, paper §7).
std::function<int()> add_smooth_command(CLI::App& app, const GlobalOptions& global);
//! `rectatlas fluid`: stable fluids on the surface (command_fluid.cpp).
std::function<int()> add_fluid_command(CLI::App& app, const GlobalOptions& global);
//! `rectatlas batch`: `atlas` over many meshes in child processes, with a resumable manifest
//! (command_batch.cpp).
std::function<int()> add_batch_command(CLI::App& app, const GlobalOptions& global);
//! Adds `demo`.
std::function<int()> add_demo_command(CLI::App& app, const GlobalOptions& global);

}  // namespace rectatlas::cli
