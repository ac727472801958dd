#pragma once
// What the pde commands (reaction-diffusion, geodesics, ...) run on: MESH|ATLAS_DIR. A mesh is
// read, repaired and made into an atlas with the atlas options; a folder written earlier by
// `rectatlas atlas` is read back (atlas_folder.h).

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/repair.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "commands.h"

namespace rectatlas::cli {

class Progress;

struct PdeInputOptions {
  std::string path;  //!< a mesh file or an atlas folder
  AtlasOptions atlas;
  mesh::RepairOptions repair;
  //! When > 0 and the input is a mesh: γ (atlas.chart.texels_per_unit) is set to this many
  //! texels per mean edge length of the repaired mesh, in place of --resolution (`smooth`: the
  //! noise of a mesh is at the scale of its edges, the filter's window a few samples).
  double texels_per_mean_edge = 0.0;
};

//! Adds the MESH|ATLAS_DIR positional, the atlas options and the repair options.
void add_pde_input_options(CLI::App& cmd, PdeInputOptions& options);

//! Adds the pde subcommand `name`: the input options above and the required -o,--out DIR.
CLI::App* add_pde_command(CLI::App& app, const std::string& name, const std::string& description,
                          PdeInputOptions& input, std::string& out_dir);

// NOLINTNEXTLINE(bugprone-exception-escape): nlohmann::json's noexcept move checks an invariant
struct PdeInput {
  chart::ChartSet charts;
  //! One texture: a per-chart packing laid out side by side.
  atlas::Atlas atlas;
  //! The first vertices of charts.mesh are the input's, in the input file's order.
  std::size_t input_vertices = 0;
  //! The input as read and repaired (its vertices are the first input_vertices of charts.mesh);
  //! an atlas folder's mesh.obj.
  Mesh input_mesh;
  //! Per vertex of input_mesh, its index in the file (repair may split a vertex in two or drop
  //! an unused one); the identity for an atlas folder.
  std::vector<Index> file_vertex;
  std::size_t file_vertices = 0;  //!< vertices in the file
  //! For report.json's "input": the file, "kind" ("mesh" or "atlas folder"), the mesh report or
  //! the folder's atlas metrics.
  nlohmann::json report;
  double seconds = 0.0;  //!< reading and making the atlas
};

//! \throws UsageError "PATH: the atlas is WxH, above the N pixels a side WHAT; lower
//! --resolution" when the single atlas is larger than an atlas image may be
//! (atlas::kMaxTextureSide).
void require_atlas_image_fits(const PdeInput& in, const std::string& path, const char* what);

//! \throws InputError (exit 3) for an unreadable mesh or a bad atlas folder; MethodError when
//! making the atlas fails.
PdeInput load_pde_input(const PdeInputOptions& options, Progress& progress);

}  // namespace rectatlas::cli
