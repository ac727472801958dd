// Bilateral smoothing of the geometry image: a noisy plane comes out flatter (by a measured
// factor), a cube keeps its edges and corners (dihedral angles within 10°), a noise-free sphere
// moves less than a stated bound, the copies of every shared sample are bit-identical after
// every iteration, 1 and 2 threads give the same bits, bad options are refused.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/smoothing.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "cli_runner.h"
#include "helpers.h"
#include "normal_noise.h"

namespace rectatlas {
namespace {

struct Made {
  Mesh mesh;
  AtlasResult made;
  atlas::Atlas single;
  pde::ChartGrids grids;
};

// The atlas at `resolution`, or at `texels_per_unit` when > 0.
Made grids_of(Mesh mesh, int resolution, double texels_per_unit = 0.0) {
  Made m;
  m.mesh = std::move(mesh);
  AtlasOptions o;
  o.chart.resolution = resolution;
  o.chart.texels_per_unit = texels_per_unit;
  m.made = make_atlas(m.mesh, o);
  m.single = atlas::side_by_side(m.made.atlas);
  pde::GridOptions go;
  go.halo = 2;
  m.grids = pde::make_chart_grids(m.made.charts, m.single, go);
  return m;
}

using test::gauss;

bool same_bits(const pde::ChartField<Eigen::Vector3d>& a,
               const pde::ChartField<Eigen::Vector3d>& b) {
  return a.values.size() == b.values.size() &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(Eigen::Vector3d)) ==
             0;
}

// Per surface sample of the grids, f at its owner copy.
template <class Fn>
void for_each_sample(const pde::ChartGrids& g, Fn&& fn) {
  for (std::size_t id = 0; id < g.topology.num_samples(); ++id) fn(id, g.halo.owner_slot[id]);
}

TEST(PdeSmoothing, NoisyPlaneBecomesFlatter) {
  // 24 × 24 quads, noise of a third of the edge along z, 2 texels per edge as `smooth` samples
  // a mesh.
  const std::size_t n = 24;
  Mesh plane = shapes::grid(n, n);
  const double edge = 1.0 / static_cast<double>(n);
  for (Vertex v : plane.vertices()) {
    const Eigen::Vector3d p = plane.position(v);
    const bool border = p.x() <= 0.0 || p.y() <= 0.0 || p.x() >= 1.0 || p.y() >= 1.0;
    if (!border) plane.position(v).z() = edge / 3.0 * gauss(v.idx());
  }
  const Made m = grids_of(std::move(plane), 0, 2.0 / edge);
  pde::SmoothingOptions o;
  o.iterations = 10;
  const pde::SmoothingResult r = pde::smooth_positions(m.grids, o);
  double before = 0.0, after = 0.0;
  std::size_t count = 0;
  for_each_sample(m.grids, [&](std::size_t id, std::size_t s) {
    if (m.grids.topology.on_boundary[id] != 0) return;
    before += std::pow(m.grids.positions.values[s].z(), 2);
    after += std::pow(r.positions.values[s].z(), 2);
    ++count;
  });
  before = std::sqrt(before / count);
  after = std::sqrt(after / count);
  std::printf("plane: %zu samples, spacing %.4g, rms height %.4g -> %.4g (x%.2f)\n", count,
              r.spacing, before, after, before / after);
  ASSERT_GT(count, 500u);
  // Measured: 2.31 times flatter (the samples' rms height); Fleishman's update: 3.4 times, but
  // it rounds the cube's edges by 23°.
  EXPECT_LT(after, before / 1.8);
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

TEST(PdeSmoothing, CubeKeepsItsEdgesAndCorners) {
  const Made m = grids_of(shapes::cube(4), RECTATLAS_TEST_ASAN ? 64 : 96);
  const pde::SmoothingResult r = pde::smooth_positions(m.grids, {});
  // The input's vertices on the smoothed surface, as the smooth command writes them.
  const std::vector<Eigen::Vector3d> p =
      pde::read_at_vertices(m.grids, m.made.charts, r.positions, m.mesh.num_vertices());
  std::map<std::pair<Index, Index>, std::vector<Face>> edges;
  for (Face f : m.mesh.faces()) {
    const auto vs = m.mesh.vertices(f);
    for (int e = 0; e < 3; ++e) {
      const Index a = vs[e].idx(), b = vs[(e + 1) % 3].idx();
      edges[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  }
  const auto normal = [&](Face f, bool smoothed) {
    const auto vs = m.mesh.vertices(f);
    const auto q = [&](int i) { return smoothed ? p[vs[i].idx()] : m.mesh.position(vs[i]); };
    return Eigen::Vector3d((q(1) - q(0)).cross(q(2) - q(0)));
  };
  double worst = 0.0;
  std::size_t sharp = 0;
  for (const auto& [e, faces] : edges) {
    ASSERT_EQ(faces.size(), 2u);
    const double before = angle(normal(faces[0], false), normal(faces[1], false));
    const double after = angle(normal(faces[0], true), normal(faces[1], true));
    worst = std::max(worst, std::abs(after - before));
    if (before > 45.0) ++sharp;
  }
  std::printf(
      "cube: %zu edges (%zu sharp), %zu extraordinary samples, max move %.3g spacings, "
      "worst dihedral change %.3g deg\n",
      edges.size(), sharp, m.grids.topology.extraordinary, r.max_move / r.spacing, worst);
  EXPECT_EQ(sharp, 12u * 4u);
  EXPECT_LT(worst, 10.0);
}

TEST(PdeSmoothing, NoiseFreeSphereMovesLittle) {
  // A fine UV sphere of radius 1: the mid-normal update leaves a sphere where it is (measured:
  // 0.012 spacings mean, 0.06 most). Fleishman's filter shrinks it by about σ_c² / R an
  // iteration: 0.39 spacings mean after 10, which this bound refuses.
  const Made m = grids_of(shapes::sphere(64, 32), RECTATLAS_TEST_ASAN ? 64 : 96);
  const pde::SmoothingResult r = pde::smooth_positions(m.grids, {});
  double radius_error = 0.0;
  for_each_sample(m.grids, [&](std::size_t, std::size_t s) {
    radius_error = std::max(radius_error, std::abs(r.positions.values[s].norm() - 1.0));
  });
  std::printf("sphere: spacing %.4g, move mean %.3g max %.3g spacings; |radius - 1| <= %.3g\n",
              r.spacing, r.mean_move / r.spacing, r.max_move / r.spacing, radius_error);
  EXPECT_LT(r.max_move, 0.1 * r.spacing);
  EXPECT_LT(r.mean_move, 0.02 * r.spacing);
}

TEST(PdeSmoothing, CopiesStayBitIdenticalAndThreadsDoNotMatter) {
  Mesh torus = shapes::torus(48, 24, 1.0, 0.4);
  for (Vertex v : torus.vertices())
    torus.position(v) *= 1.0 + 0.004 * gauss(static_cast<std::uint64_t>(v.idx()));
  const Made m = grids_of(std::move(torus), RECTATLAS_TEST_ASAN ? 64 : 96);
  const pde::HaloPlan& plan = m.grids.halo;
  for (int iterations = 1; iterations <= 3; ++iterations) {
    pde::SmoothingOptions o;
    o.iterations = iterations;
    pde::SmoothingResult one, two;
    mesh::in_arena(1, [&] { one = pde::smooth_positions(m.grids, o); });
    mesh::in_arena(2, [&] { two = pde::smooth_positions(m.grids, o); });
    EXPECT_TRUE(same_bits(one.positions, two.positions)) << iterations;
    ASSERT_EQ(one.per_iteration.size(), static_cast<std::size_t>(iterations));
    EXPECT_GT(one.mean_move, 0.0);
    std::size_t copies = 0, differ = 0;
    for (std::size_t s = 0; s < plan.sample_of_slot.size(); ++s) {
      const std::size_t id = plan.sample_of_slot[s];
      if (id == pde::kNoSample || plan.owner_slot[id] == s) continue;
      ++copies;
      if (std::memcmp(&one.positions.values[s], &one.positions.values[plan.owner_slot[id]],
                      sizeof(Eigen::Vector3d)) != 0)
        ++differ;
    }
    // And every halo copy is its source's value.
    for (std::size_t c = 0; c < plan.copy_dst.size(); ++c)
      if (std::memcmp(&one.positions.values[plan.copy_dst[c]],
                      &one.positions.values[plan.copy_src[c]], sizeof(Eigen::Vector3d)) != 0)
        ++differ;
    EXPECT_GT(copies, 100u);
    EXPECT_EQ(differ, 0u) << iterations;
  }
}

TEST(PdeSmoothing, BadOptionsAreRefused) {
  const Made m = grids_of(shapes::cube(2), 32);
  pde::SmoothingOptions o;
  o.kernel_radius = 3;  // above the halo of 2
  EXPECT_THROW(pde::smooth_positions(m.grids, o), UsageError);
  o = {};
  o.sigma_range = -1.0;
  EXPECT_THROW(pde::smooth_positions(m.grids, o), UsageError);
  o = {};
  o.sigma_spatial = std::nan("");
  EXPECT_THROW(pde::smooth_positions(m.grids, o), UsageError);
  o = {};
  o.iterations = -1;
  EXPECT_THROW(pde::smooth_positions(m.grids, o), UsageError);
}

TEST(PdeSmoothing, CliWritesItsFilesAndRefusesBadOptions) {
  const std::filesystem::path dir = test::scratch_dir("cli_smooth");
  ASSERT_EQ(test::run_cli("-q demo --shape torus --triangles 1000 -o '" + dir.string() + "/demo'")
                .exit_code,
            0);
  const std::string obj = (dir / "demo" / "torus.obj").string();
  const std::string out = (dir / "smooth").string();
  const test::CliRun run = test::run_cli("-q smooth '" + obj + "' -o '" + out +
                                         "' --iterations 3 --sigma-range 0.05 --resolution 128");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* f :
       {"smoothed.obj", "quads.obj", "geometry_image.exr", "preview.png", "report.json"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / f)) << f;
  std::ifstream in(std::filesystem::path(out) / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["iterations"], 3);
  EXPECT_EQ(report["options"]["sigma_range"], 0.05);
  EXPECT_EQ(report["per_iteration"].size(), 3u);
  EXPECT_GT(report["moved"]["mean"].get<double>(), 0.0);
  EXPECT_GT(report["quad_mesh"]["faces"].get<std::size_t>(), 1000u);
  // smoothed.obj has the input's vertices and faces, in its order.
  const auto count = [](const std::filesystem::path& file, const std::string& prefix) {
    std::ifstream f(file);
    std::size_t n = 0;
    for (std::string line; std::getline(f, line);) n += line.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  };
  EXPECT_EQ(count(std::filesystem::path(out) / "smoothed.obj", "v "), count(obj, "v "));
  EXPECT_EQ(count(std::filesystem::path(out) / "smoothed.obj", "f "), count(obj, "f "));
  for (const char* bad : {"--sigma-range -1", "--kernel-radius 5", "--iterations x"}) {
    const test::CliRun r =
        test::run_cli("-q smooth '" + obj + "' -o '" + out + "2' " + std::string(bad));
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "2"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rectatlas
