#pragma once
// Reading back an atlas output folder written by `rectatlas atlas` (mesh.obj + atlas.json), so
// that the pde commands can run on an atlas made earlier instead of making it again.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>

namespace rectatlas::cli {

//! An atlas as `rectatlas atlas` wrote it.
// clang-tidy sees nlohmann::json's noexcept move constructor call its invariant assertion, and
// so this struct's implicit move, as possibly throwing.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct AtlasFolder {
  //! The charts' mesh (mesh.obj's vertices, in its order) with its clustering, rectangles,
  //! corner_uv and borders, as make_atlas() returned them.
  chart::ChartSet charts;
  atlas::Atlas atlas;  //!< the placements of atlas.json
  //! The first vertices of charts.mesh that are the input's vertices, in the input's order.
  std::size_t input_vertices = 0;
  nlohmann::json report;  //!< atlas.json as read
};

//! \throws InputError (exit 3) naming the file and what is wrong when a file is missing,
//! atlas.json is malformed or not a rectatlas atlas, or the atlas it describes disagrees with
//! mesh.obj (chart count, rectangle sizes, the border table, a broken invariant).
AtlasFolder read_atlas_folder(const std::filesystem::path& dir);

}  // namespace rectatlas::cli
