// Stable fluids on the chart grids: the projection removes the divergence on closed shapes, a
// torus and shapes with a boundary; kinetic energy never rises without forces and falls with
// viscosity; a solid-body rotation of the sphere stays one, and its error falls as the texels
// halve; a constant dye stays constant and the total dye drifts little; back-traces across chart
// borders of a flat square land where the straight line does; 1 and 2 threads agree bitwise.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/fluid.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>

#include "helpers.h"

namespace rectatlas {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Made {
  AtlasResult made;
  atlas::Atlas single;
  pde::ChartGrids grids;
};

std::unique_ptr<Made> grids_of(const Mesh& mesh, int resolution) {
  auto m = std::make_unique<Made>();
  AtlasOptions o;
  o.chart.resolution = resolution;
  m->made = make_atlas(mesh, o);
  m->single = atlas::side_by_side(m->made.atlas);
  m->grids = pde::make_chart_grids(m->made.charts, m->single);
  return m;
}

// A smooth 3-D field with no symmetry: its tangential part has divergence and curl.
Vector3d waves(const Vector3d& x) {
  return {std::sin(2.0 * x[1] + 0.3) + 0.5 * std::cos(3.0 * x[2]),
          std::cos(1.7 * x[0] - 0.2 * x[2]) + 0.4 * std::sin(2.5 * x[2]),
          std::sin(1.3 * x[0] + 2.1 * x[1])};
}

double relative_l2_error(const Made& m, const pde::ChartField<Vector3d>& v,
                         const std::function<Vector3d(const Vector3d&)>& exact) {
  double err = 0.0, norm = 0.0;
  for (std::size_t p = 0; p < m.grids.topology.num_samples(); ++p) {
    const std::size_t slot = m.grids.halo.owner_slot[p];
    const Vector3d e = exact(m.grids.positions.values[slot]);
    err += m.grids.operators.mass[p] * (v.values[slot] - e).squaredNorm();
    norm += m.grids.operators.mass[p] * e.squaredNorm();
  }
  return std::sqrt(err / norm);
}

TEST(PdeFluid, ProjectionRemovesTheDivergence) {
  const int res = RECTATLAS_TEST_ASAN ? 48 : 128;
  const std::vector<std::pair<const char*, Mesh>> shapes{
      {"sphere", shapes::sphere(48, 24)},
      {"torus", shapes::torus(48, 24, 1.0, 0.4)},
      {"holed plate (genus 2, boundary)", shapes::holed_plate(2, 8)},
      {"terrain (boundary)", shapes::make_shape(shapes::Shape::kTerrain, 4000)}};
  for (const auto& [name, mesh] : shapes) {
    SCOPED_TRACE(name);
    const auto m = grids_of(mesh, res);
    pde::FluidOptions o;
    o.poisson.tolerance = 1e-10;
    o.poisson.max_iterations = 2000;
    pde::FluidSolver f(m->grids, o);
    f.set_velocity([](const Vector3d& x, const Vector3d&) { return waves(x); });
    const pde::FluidStepStats s = f.project();
    EXPECT_GT(s.divergence_before, 0.0);
    EXPECT_LE(s.divergence_after, 1e-6 * s.divergence_before);
    EXPECT_NEAR(f.divergence(), s.divergence_after, 1e-12 * s.divergence_before);
  }
}

TEST(PdeFluid, ProjectionRemovesTheDivergenceOnEverySharedMesh) {
  for (const char* file : {"spot.obj", "stanford-bunny.obj", "fandisk.obj", "horse.obj",
                           "feline.obj", "gargoyle.obj", "demosthenes-low-res.obj", "dragon.obj"}) {
    SCOPED_TRACE(file);
    if (RECTATLAS_TEST_ASAN && std::string(file) != "spot.obj" &&
        std::string(file) != "fandisk.obj")
      continue;
    const Mesh mesh = io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + file).mesh;
    const auto m = grids_of(mesh, 96);
    Vector3d lo = mesh.positions()[0], hi = lo;
    for (const Vector3d& x : mesh.positions()) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const double size = (hi - lo).norm();
    pde::FluidOptions o;
    o.poisson.tolerance = 1e-10;
    o.poisson.max_iterations = 2000;
    pde::FluidSolver f(m->grids, o);
    f.set_velocity([&](const Vector3d& x, const Vector3d&) { return waves(4.0 * x / size); });
    const pde::FluidStepStats s = f.project();
    EXPECT_GT(s.divergence_before, 0.0);
    EXPECT_LE(s.divergence_after, 1e-6 * s.divergence_before);
  }
}

TEST(PdeFluid, EnergyNeverRisesWithoutForcesAndViscosityDrainsIt) {
  const auto m = grids_of(shapes::torus(48, 24, 1.0, 0.4), RECTATLAS_TEST_ASAN ? 64 : 96);
  pde::FluidOptions o;
  o.initial_speed = 1.0;
  o.dt = 0.05;
  pde::FluidSolver inviscid(m->grids, o);
  o.viscosity = 0.02;
  pde::FluidSolver viscous(m->grids, o);
  const double e0 = inviscid.kinetic_energy();
  EXPECT_NEAR(viscous.kinetic_energy(), e0, 1e-12 * e0);
  double last = e0;
  for (int n = 0; n < 40; ++n) {
    inviscid.step();
    viscous.step();
    EXPECT_LE(inviscid.kinetic_energy(), last) << "step " << n;
    last = inviscid.kinetic_energy();
  }
  EXPECT_GT(last, 0.3 * e0);  // advection alone keeps most of it
  EXPECT_LT(viscous.kinetic_energy(), 0.9 * last);
}

TEST(PdeFluid, SolidBodyRotationOfTheSphereStaysOne) {
  // u = ω × x is divergence-free and a steady flow of Euler's equations (the pressure balances
  // its centripetal acceleration): after 100 steps of 0.05 (0.8 turns) it should be unchanged.
  const Vector3d omega(0.3, -0.2, 1.0);
  const auto exact = [&](const Vector3d& x) { return Vector3d(omega.cross(x)); };
  std::vector<double> errors;
  for (int res : {64, 128}) {
    if (RECTATLAS_TEST_ASAN && res > 64) break;
    const auto m = grids_of(shapes::sphere(96, 48), res);
    pde::FluidOptions o;
    o.dt = 0.05;
    o.poisson.tolerance = 1e-8;
    pde::FluidSolver f(m->grids, o);
    f.set_velocity([&](const Vector3d& x, const Vector3d&) { return exact(x); });
    f.project();
    for (int n = 0; n < 100; ++n) f.step();
    errors.push_back(relative_l2_error(*m, f.velocity(), exact));
  }
  // Measured: 9.9% and 4.8% (25% and 8.4% with keep_detail 0, the plain scheme).
  EXPECT_LT(errors[0], 0.15);
  if (errors.size() < 2) return;
  EXPECT_LT(errors[1], 0.07);
  EXPECT_LT(errors[1], 0.6 * errors[0]);  // about first order in the texel size
}

TEST(PdeFluid, ConstantDyeStaysConstantAndTotalDyeDriftsLittle) {
  const auto m = grids_of(shapes::sphere(48, 24), 64);
  pde::FluidOptions o;
  o.initial_speed = 0.5;
  o.dyes = 2;
  o.dt = 0.05;
  pde::FluidSolver f(m->grids, o);
  f.set_dye(0, [](const Vector3d&) { return 1.0; });
  f.set_dye(1, [](const Vector3d& x) { return 0.5 + 0.5 * std::tanh(4.0 * x[2]); });
  const double total = f.total_dye(1);
  const int steps = RECTATLAS_TEST_ASAN ? 200 : 1000;
  for (int n = 0; n < steps; ++n) f.step();
  double worst = 0.0;
  for (std::size_t slot : m->grids.halo.owner_slot)
    worst = std::max(worst, std::abs(f.dye(0).values[slot] - 1.0));
  EXPECT_LE(worst, 1e-12);
  // The issue asks for 1%; the conserving correction keeps it to round-off.
  EXPECT_LE(std::abs(f.total_dye(1) - total), 1e-9 * total);
}

// Arc length along the square [-1, 1]² counter-clockwise from (1, -1), and back.
double around(const Vector3d& x) {
  if (x[0] >= 1.0 - 1e-12 && x[1] < 1.0 - 1e-12) return x[1] + 1.0;
  if (x[1] >= 1.0 - 1e-12 && x[0] > -1.0 + 1e-12) return 3.0 - x[0];
  if (x[0] <= -1.0 + 1e-12 && x[1] > -1.0 + 1e-12) return 5.0 - x[1];
  return 7.0 + x[0];
}
Vector3d at_arc(double s, double z) {
  s = std::fmod(s + 8.0, 8.0);
  if (s < 2.0) return {1.0, s - 1.0, z};
  if (s < 4.0) return {3.0 - s, 1.0, z};
  if (s < 6.0) return {-1.0, 5.0 - s, z};
  return {s - 7.0, -1.0, z};
}

TEST(PdeFluid, BackTracesCrossChartBordersWhereTheUnfoldedLineDoes) {
  // The belt of the cube's four sides: a unit flow round it is straight in the unfolding, so a
  // back-trace over dt ends dt back along the belt, across the vertical edges (side runs between
  // charts that are whole faces or halves of one) and T-junctions. The charts' lattices are not
  // quite affine (Phase II fairs their borders), so the traces are not exact either.
  AtlasOptions ao;
  ao.chart.resolution = 64;
  ao.cluster.max_chart_radius = 0.0;  // the faces (one in two halves) as charts
  Made m;
  m.made = make_atlas(shapes::cube(4), ao);
  m.single = atlas::side_by_side(m.made.atlas);
  m.grids = pde::make_chart_grids(m.made.charts, m.single);
  ASSERT_GE(m.grids.topology.num_charts(), 6u);
  pde::FluidSolver f(m.grids, {});
  f.set_velocity(
      [](const Vector3d&, const Vector3d& n) { return Vector3d(Vector3d::UnitZ().cross(n)); });
  for (const double dt : {0.05, 0.5, 1.7}) {
    SCOPED_TRACE(dt);
    std::vector<double> errors;
    for (std::size_t p = 0; p < m.grids.topology.num_samples(); ++p) {
      const auto [k, at] = m.grids.topology.chart_texel(m.grids.topology.owner[p]);
      const pde::ChartPoint from{k,
                                 Vector2d(static_cast<double>(at[0]), static_cast<double>(at[1]))};
      const Vector3d x = f.position(from);
      if (std::abs(x[2]) > 1.0 - 1e-9) continue;  // on the top or bottom face
      const Vector3d want = at_arc(around(x) - dt, x[2]);
      errors.push_back((f.position(f.back_trace(from, dt)) - want).norm() / dt);
    }
    std::sort(errors.begin(), errors.end());
    ASSERT_GT(errors.size(), m.grids.topology.num_samples() / 2);
    // Measured: medians 0.1–0.4% of the trace, 90% within 2.4–6.2%.
    EXPECT_LT(errors[errors.size() / 2], 0.01);
    EXPECT_LT(errors[errors.size() * 9 / 10], 0.1);
  }
  EXPECT_GT(f.trace_counts().side_crossings + f.trace_counts().corner_crossings, 0u);
}

TEST(PdeFluid, BackTracesOnAFlatSquareMostlyFollowTheLine) {
  // A flat square cut into 60-odd charts: a constant velocity's back-trace is x − dt·u. Where
  // Phase II folds the lattice next to chart corners the trace goes astray by up to a few
  // texels; elsewhere it keeps to the line across every kind of border.
  const auto m = grids_of(shapes::grid(24, 24, 1.0, 1.0), 96);
  ASSERT_GT(m->grids.topology.num_charts(), 3u);
  pde::FluidSolver f(m->grids, {});
  const Vector3d u(0.8, 0.6, 0.0);
  f.set_velocity([&](const Vector3d&, const Vector3d&) { return u; });
  const double dt = 0.03;  // about 2.4 texels
  std::vector<double> errors;
  for (std::size_t p = 0; p < m->grids.topology.num_samples(); ++p) {
    const auto [k, at] = m->grids.topology.chart_texel(m->grids.topology.owner[p]);
    const pde::ChartPoint from{k, Vector2d(static_cast<double>(at[0]), static_cast<double>(at[1]))};
    const Vector3d x = f.position(from), want = x - dt * u;
    if (want[0] < 0.0 || want[0] > 1.0 || want[1] < 0.0 || want[1] > 1.0) continue;
    errors.push_back((f.position(f.back_trace(from, dt)) - want).norm() / (dt * u.norm()));
  }
  std::sort(errors.begin(), errors.end());
  ASSERT_GT(errors.size(), m->grids.topology.num_samples() / 2);
  EXPECT_LT(errors[errors.size() / 2], 0.02);      // median: 2% of the trace (1.4% measured)
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.2);  // 90% (17.3% measured)
  EXPECT_EQ(f.trace_counts().traces, errors.size());
  EXPECT_GT(f.trace_counts().side_crossings, 0u);
  EXPECT_GT(f.trace_counts().corner_crossings, 0u);
}

TEST(PdeFluid, TracesCountTheirCrossingsAndStopAtTheBoundary) {
  const auto m = grids_of(shapes::grid(24, 24, 1.0, 1.0), 96);
  pde::FluidOptions o;
  o.dt = 0.1;
  pde::FluidSolver f(m->grids, o);
  f.set_velocity([](const Vector3d&, const Vector3d&) { return Vector3d(0.7, 0.7, 0.0); });
  f.step();
  const pde::TraceCounts& c = f.trace_counts();
  EXPECT_GT(c.traces, m->grids.topology.num_samples());
  EXPECT_GT(c.side_crossings, 0u);
  EXPECT_GT(c.stopped_at_boundary, 0u);
}

TEST(PdeFluid, OneAndTwoThreadsAgreeBitwise) {
  const auto m = grids_of(shapes::torus(48, 24, 1.0, 0.4), 96);
  pde::FluidOptions o;
  o.initial_speed = 0.5;
  o.viscosity = 0.001;
  o.dyes = 2;
  pde::Jet jet;
  jet.position = Vector3d(1.4, 0.0, 0.0);
  jet.direction = Vector3d(0.0, 1.0, 0.0);
  jet.radius = 0.3;
  jet.dye = 1;
  o.jets = {jet};
  std::vector<std::vector<Vector3d>> velocity;
  std::vector<std::vector<double>> dye;
  for (int threads : {1, 2}) {
    mesh::in_arena(threads, [&] {
      pde::FluidSolver f(m->grids, o);
      for (int n = 0; n < 10; ++n) f.step();
      velocity.push_back(f.velocity().values);
      dye.push_back(f.dye(1).values);
    });
  }
  ASSERT_EQ(velocity[0].size(), velocity[1].size());
  for (std::size_t n = 0; n < velocity[0].size(); ++n) {
    ASSERT_TRUE(velocity[0][n] == velocity[1][n] ||
                (velocity[0][n].hasNaN() && velocity[1][n].hasNaN()))
        << n;
  }
  EXPECT_EQ(dye[0], dye[1]);
  double most = 0.0;
  for (double v : dye[0]) most = std::max(most, v);
  EXPECT_GT(most, 0.1);  // the jet released its dye
}

TEST(PdeFluid, AHugeVelocityNeitherHangsNorOverflows) {
  // Traces of thousands of texels a step: each stops after its hop limit, no cast overflows
  // (the ASan+UBSan build checks), and the step ends with a finite state.
  const auto m = grids_of(shapes::sphere(24, 12), 48);
  pde::FluidSolver f(m->grids, {});
  f.set_velocity([](const Vector3d& x, const Vector3d&) {
    return Vector3d(1e6 * Vector3d::UnitZ().cross(x));
  });
  f.step();
  EXPECT_GT(f.trace_counts().stopped_at_vertex, 0u);
  EXPECT_TRUE(std::isfinite(f.kinetic_energy()));
}

TEST(PdeFluid, BadOptionsAreRefused) {
  const auto m = grids_of(shapes::sphere(24, 12), 48);
  const auto refused = [&](const pde::FluidOptions& o, const std::string& what) {
    try {
      pde::FluidSolver f(m->grids, o);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  pde::FluidOptions o;
  o.dt = 0.0;
  refused(o, "dt must be positive");
  o = {};
  o.viscosity = -1.0;
  refused(o, "viscosity must be 0 or more");
  o = {};
  o.dyes = 4;
  refused(o, "4 dyes");
  o = {};
  o.jets.push_back({});
  o.jets[0].dye = 2;
  refused(o, "jet 0: dye 2 does not exist");
  o.jets[0].dye = -1;
  o.jets[0].radius = 0.0;
  refused(o, "jet 0: the radius must be positive");
}

}  // namespace
}  // namespace rectatlas
