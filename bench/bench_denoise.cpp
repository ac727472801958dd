// Denoising quality, side by side: fandisk and the bunny with seeded Gaussian noise along the
// vertex normals (σ = 0.2 and 0.3 × the mean edge), then the bilateral smoothing of the
// geometry image (ours, as `rectatlas smooth` at its defaults: an atlas at 2 texels per mean
// edge, 10 iterations, the smoothed samples read at the input's vertices), CGAL's smooth_shape
// (10 iterations, time steps 0.01, 0.1 and 1 × the mean edge squared) and
// angle_and_area_smoothing (10 iterations; without Ceres it moves vertices along the surface
// only), and Taubin's λ|μ smoothing (λ = 0.5, μ = −0.53, uniform weights, 10 pairs of steps).
// Per method: the mean angle between each face's normal and the clean mesh's (degrees), the
// mean distance of each vertex to its own clean position (÷ the mean edge), the mean change of
// the dihedral angle at the creases (edges of the clean mesh whose faces are > 30° apart: fandisk
// has them, the bunny a few), seconds (ours with
// the atlas, which is most of it).
//   build/release/bench/bench_denoise [iterations [normal_iterations [texels_per_edge
//       [sigma_range [sigma_normal [sigma_spatial [fleishman]]]]]]]   (sigmas in spacings;
//       0: the defaults)   DENOISE_ONLY=stanford-bunny0.2 runs one case.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/smoothing.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <CGAL/Polygon_mesh_processing/angle_and_area_smoothing.h>
#include <CGAL/Polygon_mesh_processing/smooth_shape.h>
#include <fmt/format.h>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cgal_geodesics.h"
#include "normal_noise.h"

namespace {

using namespace rectatlas;
using Positions = std::vector<Eigen::Vector3d>;

using test::gauss;

double mean_edge(const Mesh& m) {
  double sum = 0.0;
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    for (int e = 0; e < 3; ++e) sum += (m.position(v[(e + 1) % 3]) - m.position(v[e])).norm();
  }
  return sum / (3.0 * static_cast<double>(m.num_faces()));
}

Eigen::Vector3d face_normal(const Mesh& m, const Positions& p, Face f) {
  const auto v = m.vertices(f);
  return (p[v[1].idx()] - p[v[0].idx()]).cross(p[v[2].idx()] - p[v[0].idx()]);
}

Positions vertex_normals(const Mesh& m) {
  Positions n(m.num_vertices(), Eigen::Vector3d::Zero());
  for (Face f : m.faces())
    for (Vertex v : m.vertices(f)) n[v.idx()] += face_normal(m, m.positions(), f);
  for (auto& x : n) x.normalize();
  return n;
}

struct Error {
  double degrees = 0.0, distance = 0.0, crease = 0.0;
};

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// The interior edges as their two faces.
std::vector<std::array<Face, 2>> edge_faces(const Mesh& m) {
  std::map<std::pair<Index, Index>, std::vector<Face>> edges;
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    for (int e = 0; e < 3; ++e) {
      const Index a = v[e].idx(), b = v[(e + 1) % 3].idx();
      edges[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  }
  std::vector<std::array<Face, 2>> out;
  for (const auto& [e, faces] : edges)
    if (faces.size() == 2) out.push_back({faces[0], faces[1]});
  return out;
}

Error error(const Mesh& clean, const Positions& p, double edge) {
  Error e;
  // The creases: edges whose faces' normals are more than 30° apart on the clean mesh; their
  // mean change of that angle.
  std::size_t creases = 0;
  for (const auto& [f, g] : edge_faces(clean)) {
    const double before =
        angle(face_normal(clean, clean.positions(), f), face_normal(clean, clean.positions(), g));
    if (before <= 30.0) continue;
    e.crease += std::abs(angle(face_normal(clean, p, f), face_normal(clean, p, g)) - before);
    ++creases;
  }
  e.crease = creases > 0 ? e.crease / static_cast<double>(creases) : 0.0;
  for (Face f : clean.faces()) {
    const Eigen::Vector3d a = face_normal(clean, clean.positions(), f),
                          b = face_normal(clean, p, f);
    e.degrees += angle(a, b);
  }
  e.degrees /= static_cast<double>(clean.num_faces());
  for (std::size_t v = 0; v < p.size(); ++v) e.distance += (p[v] - clean.positions()[v]).norm();
  e.distance /= static_cast<double>(p.size()) * edge;
  return e;
}

struct OursOptions {
  int iterations = 0, normal_iterations = 4;
  double texels_per_edge = 2.0;
  double sigma_range_spacings = 0.0, sigma_normal = 0.0, sigma_spatial_spacings = 0.0;
  bool fleishman = false;
};

Positions ours(const Mesh& noisy, double edge, const OursOptions& oo, double& atlas_seconds) {
  const mesh::Stopwatch t;
  AtlasOptions o;
  o.chart.texels_per_unit = oo.texels_per_edge / edge;
  const AtlasResult made = make_atlas(noisy, o);
  pde::GridOptions go;
  go.halo = 2;
  go.boundary = pde::Boundary::kDirichlet;
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, atlas::side_by_side(made.atlas), go);
  atlas_seconds = t.seconds();
  pde::SmoothingOptions so;
  so.iterations = oo.iterations;
  so.normal_iterations = oo.normal_iterations;
  const double spacing =
      std::sqrt(g.operators.area / static_cast<double>(g.topology.num_samples()));
  so.sigma_range = oo.sigma_range_spacings * spacing;
  so.sigma_spatial = oo.sigma_spatial_spacings * spacing;
  so.sigma_normal = oo.sigma_normal;
  if (oo.fleishman) so.method = pde::SmoothingMethod::kFleishman;
  const pde::SmoothingResult r = pde::smooth_positions(g, so);
  // As `rectatlas smooth` writes smoothed.obj: the smoothed samples read at each vertex.
  return pde::read_at_vertices(g, made.charts, r.positions, noisy.num_vertices());
}

Positions from_cgal(const test::CgalMesh& m) {
  Positions p;
  for (auto v : m.vertices()) {
    const auto& q = m.point(v);
    p.emplace_back(q.x(), q.y(), q.z());
  }
  return p;
}

Positions taubin(const Mesh& m, int pairs) {
  std::vector<std::vector<Index>> ring(m.num_vertices());
  for (Face f : m.faces()) {
    const auto v = m.vertices(f);
    for (int e = 0; e < 3; ++e) {
      const Index a = v[e].idx(), b = v[(e + 1) % 3].idx();
      ring[a].push_back(b);
      ring[b].push_back(a);
    }
  }
  Positions p = m.positions();
  for (int it = 0; it < 2 * pairs; ++it) {
    const double k = it % 2 == 0 ? 0.5 : -0.53;
    Positions q = p;
    for (std::size_t v = 0; v < p.size(); ++v) {
      if (ring[v].empty()) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (Index u : ring[v]) mean += p[u];
      q[v] = p[v] + k * (mean / static_cast<double>(ring[v].size()) - p[v]);
    }
    p = std::move(q);
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  OursOptions oo;
  const auto arg = [&](int i, double fallback) { return argc > i ? std::atof(argv[i]) : fallback; };
  oo.iterations = static_cast<int>(arg(1, 0));
  oo.normal_iterations = static_cast<int>(arg(2, 4));
  oo.texels_per_edge = arg(3, 2.0);
  oo.sigma_range_spacings = arg(4, 0.0);
  oo.sigma_normal = arg(5, 0.0);
  oo.sigma_spatial_spacings = arg(6, 0.0);
  oo.fleishman = arg(7, 0.0) != 0.0;
  const char* only = std::getenv("DENOISE_ONLY");
  namespace pmp = CGAL::Polygon_mesh_processing;
  for (const char* name : {"fandisk", "stanford-bunny"}) {
    if (only != nullptr && std::string(only).find(name) == std::string::npos) continue;
    const Mesh clean =
        io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + name + ".obj").mesh;
    const double edge = mean_edge(clean);
    const Positions normal = vertex_normals(clean);
    for (double sigma : {0.2, 0.3}) {
      if (only != nullptr &&
          std::string(only).find(std::to_string(sigma).substr(0, 3)) == std::string::npos)
        continue;
      Mesh noisy = clean;
      for (Vertex v : noisy.vertices())
        noisy.position(v) += sigma * edge * gauss(v.idx()) * normal[v.idx()];
      std::printf("\n%s, %zu vertices, noise sigma = %.1f x mean edge (%.4g)\n\n", name,
                  clean.num_vertices(), sigma, edge);
      std::printf(
          "| method | normal error (deg) | vertex distance / mean edge | crease angle change "
          "(deg) | seconds |\n");
      std::printf("|---|---:|---:|---:|---:|\n");
      const auto row = [&](const std::string& method, const Positions& p, double seconds) {
        const Error e = error(clean, p, edge);
        std::printf("| %s | %.2f | %.3f | %.1f | %.3f |\n", method.c_str(), e.degrees, e.distance,
                    e.crease, seconds);
      };
      row("noisy", noisy.positions(), 0.0);
      {
        mesh::Stopwatch t;
        double atlas_s = 0.0;
        const Positions p = ours(noisy, edge, oo, atlas_s);
        row("ours (bilateral on the chart grids)", p, t.seconds());
        std::printf("|   of which atlas and grids | | | | %.3f |\n", atlas_s);
      }
      // The time step is an area (the flow moves by about t × the mean curvature): three
      // steps a decade apart, each row its own.
      for (double k : {0.01, 0.1, 1.0}) {
        test::CgalMesh cm = test::to_cgal(noisy);
        mesh::Stopwatch t;
        pmp::smooth_shape(cm, k * edge * edge, CGAL::parameters::number_of_iterations(10));
        row(fmt::format("CGAL smooth_shape (t = {} edge², 10 it)", k), from_cgal(cm), t.seconds());
      }
      {
        test::CgalMesh cm = test::to_cgal(noisy);
        mesh::Stopwatch t;
        pmp::angle_and_area_smoothing(cm, CGAL::parameters::number_of_iterations(10));
        row("CGAL angle_and_area_smoothing (10 it)", from_cgal(cm), t.seconds());
      }
      {
        mesh::Stopwatch t;
        const Positions p = taubin(noisy, 10);
        row("Taubin 0.5 / -0.53 (10 pairs)", p, t.seconds());
      }
    }
  }
  return 0;
}
