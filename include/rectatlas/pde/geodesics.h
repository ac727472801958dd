#pragma once
//! \file geodesics.h
//! \brief Geodesic distance on the chart grids by fast marching (Carr et al. 2006, §7: "geodesic
//! distance … computed by fast marching on the geometry image"), and geodesic paths descending it.
//!
//! One unknown per surface sample id, so the front crosses chart borders through the samples the
//! charts share; a sample's neighbours are those of the triangles of every texel cell at every
//! copy of it (both splittings of each cell), so extraordinary vertices and the mesh boundary need
//! no special case. Each triangle is updated in its own metric: unfolded in 3D from the samples'
//! positions, the distance at its third corner is that from the virtual point source whose
//! distances to the other two are theirs (Novotni–Klein; docs/pde.md, "Geodesics"). Samples near
//! a source start from their exact (3D) distance. The march is sequential, its heap ordered by
//! (distance, sample id): the result does not depend on threads.
//!
//! \code
//!   const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
//!   const pde::GeodesicSource s[] = {pde::GeodesicSource::at_vertex(0)};
//!   const pde::GeodesicResult d = pde::geodesic_distance(g, made.charts, s);
//!   const auto at_vertices = pde::read_at_vertices(g, made.charts, d.field, n);
//! \endcode

#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/pde/chart_grids.h>

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace rectatlas::pde {

//! A source: a vertex of the chart set's mesh (the input's vertices come first there, in the
//! input's order), or a point of one of its faces.
struct GeodesicSource {
  Index vertex = kInvalidIndex;  //!< used when valid
  atlas::SurfacePoint point;     //!< used when vertex is kInvalidIndex

  static GeodesicSource at_vertex(Index v) { return {v, {}}; }
  static GeodesicSource at_point(const atlas::SurfacePoint& p) { return {kInvalidIndex, p}; }
};

struct GeodesicOptions {
  //! Samples within this many texel rings (through the cell triangles, across charts) of the
  //! sample nearest a source start from their straight-line distance to it, 0 … 16: exact to
  //! O(κ² r³) on a smooth surface. Measured (mean relative error): 1, 2 and 4 rings within 3% of
  //! each other on the sphere at 256 texels and on spot against CGAL; 0 rings 3× worse on the
  //! sphere at 256, 8 rings worse on both (the chord's error, and a crease cut short on spot).
  int exact_rings = 4;
  //! Samples farther than this are left at +infinity (the march stops there); ∞: the whole
  //! surface.
  double max_distance = std::numeric_limits<double>::infinity();
};

struct GeodesicResult {
  //! Per surface sample id (TexelTopology), its distance; +∞ where no front reached (another
  //! component of the surface, or beyond max_distance).
  std::vector<double> distance;
  //! The same on the chart grids: every copy of a sample equal, halo exchanged (mirrored at the
  //! mesh boundary).
  ChartField<double> field;
  //! Per source, its 3D point and the sample nearest it.
  std::vector<Eigen::Vector3d> source_points;
  std::vector<std::size_t> source_samples;
  //! Per source, the radius within which every sample started from its straight-line distance
  //! (the nearest of the samples just beyond the exact rings).
  std::vector<double> exact_radius;
  std::size_t reached = 0;  //!< samples with a finite distance
  std::size_t updates = 0;  //!< triangle updates evaluated
  double max_value = 0.0;   //!< largest finite distance
  double seconds = 0.0;
};

//! The distance from the nearest of `sources` at every sample of the grids.
//! \throws UsageError for no source, a vertex or face out of range, barycentric weights that
//! are not finite, or options out of range.
GeodesicResult geodesic_distance(const ChartGrids& grids, const chart::ChartSet& charts,
                                 std::span<const GeodesicSource> sources,
                                 const GeodesicOptions& options = {});

//! The distance at each of the first `count` vertices of the chart set's mesh: read back from
//! the grids (read_at_vertices()), except within a source's exact radius, where it is the
//! straight-line distance the march started from (0 at a source vertex).
//! \throws UsageError as read_at_vertices().
std::vector<double> geodesic_at_vertices(const ChartGrids& grids, const chart::ChartSet& charts,
                                         const GeodesicResult& result, std::size_t count);

struct GeodesicPathOptions {
  double step = 0.25;         //!< texels per step of the descent
  std::size_t max_steps = 0;  //!< 0: 8 × (the chart sizes' sum) + 1000
};

struct GeodesicPath {
  std::vector<Eigen::Vector3d> points;  //!< from the start to the source it reached
  double length = 0.0;                  //!< of the polyline
  bool reached = false;                 //!< it ended at a source (not at its step limit)
};

//! The path from `from` down the distance to the nearest source: steepest descent in the
//! metric of each texel cell, crossing chart borders through the side runs' frame changes, its
//! last point the source.
//! \throws UsageError as geodesic_distance() for `from`, or when `result` is not of `grids`.
GeodesicPath geodesic_path(const ChartGrids& grids, const chart::ChartSet& charts,
                           const GeodesicResult& result, const GeodesicSource& from,
                           const GeodesicPathOptions& options = {});

}  // namespace rectatlas::pde
