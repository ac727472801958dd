#pragma once
//! \file chart_grids.h
//! \brief Everything the image-space PDEs need of one atlas, built once: the texel topology, the
//! grid layout with its halo plan, the surface positions and mesh locations of every sample, and
//! the intrinsic operators; with the transfers between per-vertex fields, chart grids and atlas
//! images.
//!
//! \code
//!   const rectatlas::AtlasResult made = rectatlas::make_atlas(mesh);
//!   const pde::ChartGrids grids = pde::make_chart_grids(made.charts, made.atlas);
//!   pde::ChartField<double> f = pde::sample_vertex_field<double>(grids, made.charts, values);
//! \endcode

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/pde/halo.h>
#include <rectatlas/pde/operators.h>
#include <rectatlas/pde/topology.h>

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

namespace rectatlas::pde {

struct GridOptions {
  int halo = 1;  //!< rings, 1 … 4
  Boundary boundary = Boundary::kMirror;
  //! Threads of the setup (0: all cores); no result depends on it. The per-step kernels
  //! (exchange(), sync(), apply_laplacian(), the transfers) run in the caller's task arena.
  int threads = 0;
};

struct ChartGrids {
  TexelTopology topology;
  std::shared_ptr<const GridLayout> layout;
  HaloPlan halo;
  //! Surface positions, exchanged; beyond the mesh boundary NaN (no surface there).
  ChartField<Eigen::Vector3d> positions;
  //! Per local sample (TexelTopology::local), where it lies on the chart set's mesh.
  std::vector<atlas::SurfacePoint> locations;
  //! K and M. The per-sample metric of gradient() and divergence() is not kept here (28 MB on
  //! the bunny at 1024 texels, and neither application needs it): sample_metric(positions).
  SurfaceOperators operators;
  struct Seconds {
    double topology = 0.0, sampling = 0.0, halo = 0.0, operators = 0.0, total = 0.0;
  } seconds;
};

//! \pre the chart set and atlas pass check_chart_set() and check_atlas() (make_atlas() checks
//! both); a per-chart packing is laid out with side_by_side() first.
//! \throws UsageError for invalid options.
ChartGrids make_chart_grids(const chart::ChartSet& charts, const atlas::Atlas& atlas,
                            const GridOptions& options = {});

//! A per-vertex field of the chart set's mesh (one value per vertex: the input's vertices come
//! first there, in the input's order) interpolated at every sample; halo exchanged. Runs in the
//! caller's task arena.
//! \throws UsageError when values has fewer entries than the mesh has vertices.
template <class T>
ChartField<T> sample_vertex_field(const ChartGrids& grids, const chart::ChartSet& charts,
                                  std::span<const T> values);

//! The field at each of the first `count` vertices of the chart set's mesh, bilinear in the
//! texel cell that holds the vertex in its first face's chart.
template <class T>
std::vector<T> read_at_vertices(const ChartGrids& grids, const chart::ChartSet& charts,
                                const ChartField<T>& field, std::size_t count);

//! The cores as a W × H atlas image (pixel (x, y) at y·W + x, y = 0 the bottom row, as
//! atlas::GeometryImage), `background` where no chart is.
template <class T>
std::vector<T> to_atlas_image(const ChartGrids& grids, const atlas::Atlas& atlas,
                              const ChartField<T>& field, const T& background = zero<T>());

}  // namespace rectatlas::pde
