#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/random.h>
#include <rectatlas/mesh/surface_distance.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace rectatlas::mesh {
namespace {

// A sum with Neumaier's compensation: a million terms add up to within a few roundings.
struct CompensatedSum {
  double sum = 0.0, error = 0.0;
  void add(double x) {
    const double t = sum + x;
    error += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + error; }
};

constexpr std::size_t kMaxSamples = std::size_t{1} << 31;

}  // namespace

std::vector<Eigen::Vector3d> surface_samples(TriangleSpans surface,
                                             const SurfaceDistanceOptions& options) {
  if (!std::isfinite(options.samples_per_area) || options.samples_per_area < 0.0)
    throw UsageError(
        fmt::format("surface_distance: samples_per_area must be finite and at least 0, not {}",
                    options.samples_per_area));
  const auto& tris = surface.triangles;
  const auto& pos = surface.positions;
  std::vector<char> used(pos.size(), 0);
  for (const auto& t : tris)
    for (const Index v : t) {
      if (v >= pos.size())
        throw UsageError(fmt::format(
            "surface_distance: vertex index {} is out of range of positions ({})", v, pos.size()));
      used[v] = 1;
    }
  std::vector<Eigen::Vector3d> samples;
  for (std::size_t v = 0; v < pos.size(); ++v)
    if (used[v] != 0) samples.push_back(pos[v]);

  std::vector<double> area(tris.size());
  double total = 0.0;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    area[f] = 0.5 * (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]).norm();
    total += area[f];
  }
  const double density = options.samples_per_area > 0.0 ? options.samples_per_area
                         : total > 0.0 ? static_cast<double>(options.face_samples) / total
                                       : 0.0;
  if (!(density * total < static_cast<double>(kMaxSamples)))
    throw UsageError(fmt::format(
        "surface_distance: {} samples per area on an area of {} make more than 2^31 samples",
        density, total));
  // Systematic sampling: face f gets the integers in [offset + S_f, offset + S_{f+1}), S the
  // running sum of density × area, one random offset for the whole surface.
  std::vector<std::size_t> first(tris.size() + 1, 0);
  const double offset = uniform(options.seed, 0);
  double running = 0.0;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    running += density * area[f];
    first[f + 1] = static_cast<std::size_t>(std::floor(offset + running));
  }
  const std::size_t vertices = samples.size();
  samples.resize(vertices + first.back());
  in_arena(options.threads, [&] {
    parallel_for(tris.size(), 1024, [&](std::size_t f) {
      const auto& t = tris[f];
      for (std::size_t j = first[f]; j < first[f + 1]; ++j) {
        // The square root makes the samples uniform in area (Osada et al. 2002, eq. 1).
        const double r1 = std::sqrt(uniform(options.seed, 2 * j + 1));
        const double r2 = uniform(options.seed, 2 * j + 2);
        samples[vertices + j] =
            (1.0 - r1) * pos[t[0]] + r1 * (1.0 - r2) * pos[t[1]] + r1 * r2 * pos[t[2]];
      }
    });
  });
  return samples;
}

DirectedDistance directed_distance(std::span<const Eigen::Vector3d> points, const TriangleTree& to,
                                   int threads) {
  std::vector<double> d2(points.size());
  to.squared_distances(points, d2, threads);
  DirectedDistance r;
  r.samples = points.size();
  if (points.empty()) return r;
  CompensatedSum sum, sum2;
  double max2 = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    sum.add(std::sqrt(d2[i]));
    sum2.add(d2[i]);
    if (d2[i] > max2) {
      max2 = d2[i];
      r.farthest = points[i];
    }
  }
  const auto n = static_cast<double>(points.size());
  r.mean = sum.value() / n;
  r.rms = std::sqrt(sum2.value() / n);
  r.max = std::sqrt(max2);
  return r;
}

SurfaceDistanceResult surface_distance(TriangleSpans a, TriangleSpans b,
                                       const SurfaceDistanceOptions& options) {
  if (a.triangles.empty()) throw UsageError("surface_distance: a.triangles is empty");
  if (b.triangles.empty()) throw UsageError("surface_distance: b.triangles is empty");
  const std::vector<Eigen::Vector3d> on_a = surface_samples(a, options);
  const std::vector<Eigen::Vector3d> on_b = surface_samples(b, options);
  SurfaceDistanceResult r;
  r.a_to_b = directed_distance(on_a, TriangleTree(b, options.threads), options.threads);
  r.b_to_a = directed_distance(on_b, TriangleTree(a, options.threads), options.threads);
  r.hausdorff = std::max(r.a_to_b.max, r.b_to_a.max);
  r.mean = 0.5 * (r.a_to_b.mean + r.b_to_a.mean);
  r.samples = r.a_to_b.samples + r.b_to_a.samples;
  return r;
}

SurfaceDistanceResult surface_distance(const Mesh& a, const Mesh& b,
                                       const SurfaceDistanceOptions& options) {
  if (a.num_faces() == 0) throw UsageError("surface_distance: mesh a has no faces");
  if (b.num_faces() == 0) throw UsageError("surface_distance: mesh b has no faces");
  const std::vector<std::array<Index, 3>> ta = mesh_triangles(a), tb = mesh_triangles(b);
  return surface_distance(TriangleSpans{a.positions(), ta}, TriangleSpans{b.positions(), tb},
                          options);
}

}  // namespace rectatlas::mesh
