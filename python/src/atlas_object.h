#pragma once
// rectatlas.Atlas: the result of make_atlas() with the input it was made from, so that every
// output vertex and face can be traced back to the arrays the caller passed in.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <commands.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "errors.h"

namespace rectatlas::python {

//! Where each output vertex and face lies on the input (computed on first use).
struct Provenance {
  std::vector<std::int64_t> source_face;    //!< per output face, the input face holding it
  std::vector<std::int64_t> vertex_source;  //!< per output vertex, its input vertex or −1
  std::vector<std::int64_t> vertex_face;    //!< per output vertex, an input face holding it
  //! per output vertex, its weights of vertex_face's corners (in the input's corner order)
  std::vector<Eigen::Vector3d> vertex_barycentric;
};

struct AtlasData {
  PolygonSoup input;            //!< the arrays as passed (positions and corners)
  mesh::RepairResult repaired;  //!< the mesh make_atlas() was given, with its source maps
  AtlasResult made;
  cli::AtlasOptions options;
  atlas::Atlas single;  //!< made.atlas, per-chart textures laid side by side (the pictures')
  std::vector<std::array<Index, 3>> faces;         //!< of made.charts.mesh
  std::vector<std::array<Eigen::Vector2d, 3>> uv;  //!< atlas_uv(), per face corner
  nlohmann::json report;                           //!< atlas.json's content, less timings
  double seconds_make_atlas = 0.0, seconds_total = 0.0;
  std::optional<Provenance> provenance;
  //! Made by the first PDE call that needs them (per halo and boundary), which may run without
  //! the GIL: under grids_mutex. A map's elements stay where they are as others are added.
  std::map<std::pair<int, int>, pde::ChartGrids> grids;
  std::mutex grids_mutex;
};

//! Repairs the soup as the CLI does, makes the atlas and what the result object shows; the
//! caller has released the GIL. \throws as mesh::repair() and make_atlas().
void make_atlas_data(AtlasData& data, const mesh::RepairOptions& repair,
                     const ProgressHook& progress);

//! Computed once, then kept (callers hold the GIL, which serializes them).
const Provenance& provenance(AtlasData& data);
//! The chart grids over `single` with this halo and boundary (the threads are the atlas's),
//! made once; callable without the GIL.
const pde::ChartGrids& chart_grids(AtlasData& data, int halo = 1,
                                   pde::Boundary boundary = pde::Boundary::kMirror);

//! Adds the class rectatlas.Atlas.
void bind_atlas_class(py::module_& m);

}  // namespace rectatlas::python
