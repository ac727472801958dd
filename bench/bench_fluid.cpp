// Stable fluids on the bunny's chart grids: full steps per second (advection of velocity and dye,
// the projection to a relative residual of 1e-4) and the seconds per stage, at the resolutions
// that give about 0.2M, 0.8M and 3.2M samples, on the threads oneTBB has; and the memory the
// solver adds to the grids.
//   build/release/bench/bench_fluid [RESOLUTION …]   (default: 512 1024 2048)
// Flow: three jets as `rectatlas fluid` places them by default plus a random start of 0.05 D/s
// (D the bounding-box diagonal), dt 0.02 s, 20 steps of warm-up, then 100 timed.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/fluid.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <Eigen/Geometry>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace rectatlas;
using Eigen::Vector3d;

// Resident memory now, MB (Linux).
double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0.0, resident = 0.0;
  statm >> pages >> resident;
  return resident * 4096.0 / (1024.0 * 1024.0);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> resolutions;
  for (int a = 1; a < argc; ++a) resolutions.push_back(std::atoi(argv[a]));
  if (resolutions.empty()) resolutions = {512, 1024, 2048};
  const Mesh mesh =
      io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/stanford-bunny.obj").mesh;
  Vector3d lo = mesh.positions()[0], hi = lo;
  for (const Vector3d& x : mesh.positions()) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double size = (hi - lo).norm();
  const Vector3d centre = 0.5 * (lo + hi);
  std::printf(
      "resolution samples steps/s ms/step reconstruct dye viscosity velocity forces projection "
      "poisson_it setup_s solver_MB\n");
  for (const int res : resolutions) {
    AtlasOptions ao;
    ao.chart.resolution = res;
    const AtlasResult made = make_atlas(mesh, ao);
    const atlas::Atlas single = atlas::side_by_side(made.atlas);
    const pde::ChartGrids grids = pde::make_chart_grids(made.charts, single);
    pde::FluidOptions o;
    o.dyes = 3;
    o.initial_speed = 0.05 * size;
    const std::array<Vector3d, 3> out{Vector3d(1.0, 0.6, 0.2).normalized(),
                                      Vector3d(-0.8, 0.3, 0.7).normalized(),
                                      Vector3d(0.1, -0.9, -0.5).normalized()};
    for (int k = 0; k < 3; ++k) {
      Vector3d best = centre;
      double reach = -1e300;
      for (std::size_t slot : grids.halo.owner_slot) {
        const Vector3d& x = grids.positions.values[slot];
        if ((x - centre).dot(out[k]) > reach) {
          reach = (x - centre).dot(out[k]);
          best = x;
        }
      }
      pde::Jet j;
      j.position = best;
      j.direction = out[(k + 1) % 3].cross(best - centre);
      j.strength = 8.0 * size;
      j.radius = 0.07 * size;
      j.dye = k;
      j.dye_rate = 2.0;
      o.jets.push_back(j);
    }
    const double before = resident_mb();
    pde::FluidSolver f(grids, o);
    const double solver_mb = resident_mb() - before;
    for (int n = 0; n < 20; ++n) f.step();
    const pde::FluidSolver::Seconds s0 = f.seconds();
    long long iterations = 0;
    constexpr int kSteps = 100;
    const mesh::Stopwatch watch;
    for (int n = 0; n < kSteps; ++n) iterations += f.step().poisson.iterations;
    const double seconds = watch.seconds();
    const pde::FluidSolver::Seconds& s = f.seconds();
    const auto ms = [&](double a, double b) { return 1000.0 * (a - b) / kSteps; };
    std::printf("%d %zu %.1f %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.1f %.2f %.0f\n", res,
                grids.topology.num_samples(), kSteps / seconds, 1000.0 * seconds / kSteps,
                ms(s.reconstruct, s0.reconstruct), ms(s.advect_dye, s0.advect_dye),
                ms(s.viscosity, s0.viscosity), ms(s.advect_velocity, s0.advect_velocity),
                ms(s.forces, s0.forces), ms(s.projection, s0.projection),
                static_cast<double>(iterations) / kSteps, s.setup, solver_mb);
  }
  return 0;
}
