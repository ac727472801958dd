#pragma once
//! \file surface_distance.h
//! \brief The distance between two triangle surfaces, sampled both ways: points on A measured to
//! B and points on B measured to A (as Metro, Cignoni et al. 1998), with the symmetric Hausdorff
//! distance. It is a lower bound of the true Hausdorff distance, tight as the samples grow dense.

#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace rectatlas::mesh {

struct SurfaceDistanceOptions {
  //! Face samples per unit area (squared length units of the input) on each surface, besides its
  //! vertices; 0: `face_samples` on each surface.
  double samples_per_area = 0.0;
  //! About this many face samples on each surface when samples_per_area is 0, spread by area.
  std::size_t face_samples = 100000;
  //! Seed of the face samples' positions.
  std::uint64_t seed = 1;
  //! Worker threads; 0: all cores. The result never depends on it.
  int threads = 0;
};

//! Distances from the samples of one surface to the other surface.
struct DirectedDistance {
  double mean = 0.0;
  double rms = 0.0;
  double max = 0.0;
  //! The first sample at distance `max`.
  Eigen::Vector3d farthest = Eigen::Vector3d::Zero();
  std::size_t samples = 0;
};

struct SurfaceDistanceResult {
  DirectedDistance a_to_b;  //!< samples on A, measured to B
  DirectedDistance b_to_a;  //!< samples on B, measured to A
  double hausdorff = 0.0;   //!< max(a_to_b.max, b_to_a.max)
  double mean = 0.0;        //!< (a_to_b.mean + b_to_a.mean) / 2
  std::size_t samples = 0;  //!< a_to_b.samples + b_to_a.samples
};

//! The samples of a surface: its vertices that belong to a triangle, in index order, then the
//! face samples of the options, triangle by triangle, each uniform in its triangle. How many a
//! triangle gets is its share of the running area (systematic sampling, so the count matches
//! the area to within one sample); where is a hash of the seed and the sample's number.
//! \throws UsageError for a negative or non-finite samples_per_area, more than 2^31 samples, or
//! a vertex index out of range of the positions.
std::vector<Eigen::Vector3d> surface_samples(TriangleSpans surface,
                                             const SurfaceDistanceOptions& options = {});

//! Distances from the points to the tree's surface, in parallel over the points; the sums run in
//! point order, so the result is the same on any thread count. threads: 0 is all cores.
DirectedDistance directed_distance(std::span<const Eigen::Vector3d> points, const TriangleTree& to,
                                   int threads = 0);

//! surface_samples() of A measured to B and of B measured to A.
//! Cost: a TriangleTree of each, O(n log n), and a query per sample.
//! \throws UsageError when a or b has no triangles, and as surface_samples() and TriangleTree.
SurfaceDistanceResult surface_distance(TriangleSpans a, TriangleSpans b,
                                       const SurfaceDistanceOptions& options = {});
//! The same for the faces of two meshes.
SurfaceDistanceResult surface_distance(const Mesh& a, const Mesh& b,
                                       const SurfaceDistanceOptions& options = {});

}  // namespace rectatlas::mesh
