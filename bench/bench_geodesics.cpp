// Geodesic distance by fast marching on the chart grids against CGAL's exact polyhedral
// geodesics (Surface_mesh_shortest_path) and CGAL's heat method (Heat_method_3), on shared
// meshes: mean and max relative error at the mesh's vertices farther than 3 mean edges from the
// source, and the times of all three.
//   bench_geodesics [--resolution R] [--sources N] [--seed S] [MESH.obj ...]
// (default: the bunny, horse and feline of ../shared/meshes at resolution 1024, 10 sources each).

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/geodesics.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "cgal_geodesics.h"

namespace {

using namespace rectatlas;

struct Error {
  double sum = 0.0, max = 0.0;
  std::size_t count = 0;
  void add(const std::vector<double>& got, const std::vector<double>& exact, double near) {
    for (std::size_t v = 0; v < exact.size(); ++v) {
      if (!(exact[v] > near)) continue;
      const double r = std::abs(got[v] - exact[v]) / exact[v];
      sum += std::isfinite(r) ? r : 1.0;
      max = std::max(max, std::isfinite(r) ? r : 1.0);
      ++count;
    }
  }
  double mean() const { return sum / static_cast<double>(std::max<std::size_t>(count, 1)); }
};

void run(const std::string& path, int resolution, int sources, unsigned seed) {
  const mesh::RepairResult read = io::read_mesh(path);
  const Mesh& m = read.mesh;
  AtlasOptions o;
  o.chart.resolution = resolution;
  mesh::Stopwatch lap;
  const AtlasResult made = make_atlas(m, o);
  const double atlas_s = lap.lap();
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  const double grids_s = lap.lap();
  test::CgalMesh cm = test::to_cgal(m);
  test::CgalHeat heat(cm);
  const double heat_setup_s = lap.lap();
  double edge = 0.0;
  for (Edge e : m.edges())
    edge += (m.position(m.to_vertex(m.halfedge(e, 0))) - m.position(m.to_vertex(m.halfedge(e, 1))))
                .norm();
  edge /= static_cast<double>(m.num_edges());
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, m.num_vertices() - 1);
  Error ours, heat_error;
  double ours_s = 0.0, ours_cpu = 0.0, exact_s = 0.0, heat_s = 0.0;
  for (int n = 0; n < sources; ++n) {
    const std::size_t s = pick(rng);
    lap.lap();
    const std::clock_t cpu = std::clock();
    const pde::GeodesicSource src[] = {pde::GeodesicSource::at_vertex(static_cast<Index>(s))};
    const pde::GeodesicResult d = pde::geodesic_distance(g, made.charts, src);
    ours_s += lap.lap();
    ours_cpu += static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    const auto at = pde::geodesic_at_vertices(g, made.charts, d, m.num_vertices());
    lap.lap();
    const auto exact = test::cgal_exact_distances(cm, s);
    exact_s += lap.lap();
    const auto h = heat.distances(s);
    heat_s += lap.lap();
    Error one;
    one.add(at, exact, 3.0 * edge);
    ours.add(at, exact, 3.0 * edge);
    heat_error.add(h, exact, 3.0 * edge);
    std::printf("  source %zu: ours mean %.5f max %.5f in %.3f s (%zu samples)\n", s, one.mean(),
                one.max, d.seconds, d.distance.size());
    std::fflush(stdout);
  }
  const double per = 1.0 / sources;
  std::printf(
      "| %s | %zu | %zu | %.3f%% | %.2f%% | %.3f s | %.3f s | %.3f%% | %.2f%% | %.3f s (+%.2f s "
      "setup) | %.2f s |\n",
      path.substr(path.find_last_of('/') + 1).c_str(), m.num_faces(), g.topology.num_samples(),
      100 * ours.mean(), 100 * ours.max, ours_s * per,
      ours_s * per * 1e6 / static_cast<double>(g.topology.num_samples()), 100 * heat_error.mean(),
      100 * heat_error.max, heat_s * per, heat_setup_s, exact_s * per);
  std::printf(
      "  (atlas %.1f s, grids %.2f s; ours %.3f s of CPU per source, %.3f s per 1M samples)\n",
      atlas_s, grids_s, ours_cpu * per,
      ours_cpu * per * 1e6 / static_cast<double>(g.topology.num_samples()));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int resolution = 1024, sources = 10;
  unsigned seed = 1;
  std::vector<std::string> meshes;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--resolution" && a + 1 < argc)
      resolution = std::atoi(argv[++a]);
    else if (arg == "--sources" && a + 1 < argc)
      sources = std::atoi(argv[++a]);
    else if (arg == "--seed" && a + 1 < argc)
      seed = static_cast<unsigned>(std::atoi(argv[++a]));
    else
      meshes.push_back(arg);
  }
  if (meshes.empty())
    for (const char* f : {"stanford-bunny.obj", "horse.obj", "feline.obj"})
      meshes.push_back(std::string(RECTATLAS_SHARED_MESHES) + "/" + f);
  std::printf(
      "| mesh | faces | samples | ours mean | ours max | ours s | ours s per 1M samples | heat "
      "mean | heat max | heat s | exact s |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& m : meshes) run(m, resolution, sources, seed);
  return 0;
}
