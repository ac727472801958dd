// Fast marching on the chart grids against CGAL's exact polyhedral geodesics
// (Surface_mesh_shortest_path) on a shared mesh, read back at the mesh's vertices.

#include <rectatlas/io/read.h>
#include <rectatlas/pde/geodesics.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cgal_geodesics.h"
#include "helpers.h"

namespace rectatlas {
namespace {

TEST(PdeGeodesicsCgal, SpotAgainstExactGeodesics) {
  const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj";
  const mesh::RepairResult read = io::read_mesh(path);
  const Mesh& m = read.mesh;
  AtlasOptions o;
  o.chart.resolution = RECTATLAS_TEST_ASAN ? 128 : 256;
  const AtlasResult made = make_atlas(m, o);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  test::CgalMesh cm = test::to_cgal(m);
  double edge = 0.0;
  for (Edge e : m.edges())
    edge += (m.position(m.to_vertex(m.halfedge(e, 0))) - m.position(m.to_vertex(m.halfedge(e, 1))))
                .norm();
  edge /= static_cast<double>(m.num_edges());
  double mean = 0.0, max = 0.0;
  std::size_t count = 0;
  for (const Index source : {Index(0), Index(1234), Index(2500)}) {
    const pde::GeodesicSource src[] = {pde::GeodesicSource::at_vertex(source)};
    const pde::GeodesicResult d = pde::geodesic_distance(g, made.charts, src);
    const auto ours = pde::geodesic_at_vertices(g, made.charts, d, m.num_vertices());
    const auto exact = test::cgal_exact_distances(cm, source);
    EXPECT_EQ(ours[source], 0.0);
    for (std::size_t v = 0; v < m.num_vertices(); ++v) {
      if (exact[v] <= 3.0 * edge) continue;
      const double r = std::abs(ours[v] - exact[v]) / exact[v];
      mean += r;
      max = std::max(max, r);
      ++count;
    }
  }
  mean /= static_cast<double>(count);
  std::printf("spot at %d: mean relative error %.5f, max %.5f over %zu vertices\n",
              o.chart.resolution, mean, max, count);
  // Measured: mean 0.18%, max 5.8% at 256; mean 0.41%, max 11.1% at 128 (ASan). The largest
  // errors are at vertices a few texels beyond the exact rings, so they halve as texels do.
  EXPECT_LT(mean, 0.01);
  EXPECT_LT(max, RECTATLAS_TEST_ASAN ? 0.15 : 0.08);
}

}  // namespace
}  // namespace rectatlas
