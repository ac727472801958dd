#pragma once
// Seed faces (§4.5): an advancing front over the unassigned faces, started from feature regions
// (mesh boundaries, creases, existing clusters); the last face it reaches seeds a new cluster.

#include "cluster/growth.h"

namespace rectatlas::cluster::detail {

struct Gaps {
  double unassigned_area = 0.0;
  double largest_region_area = 0.0;
  std::size_t regions = 0;
};

//! Area of the unassigned faces and of the largest connected unassigned region.
Gaps measure_gaps(const MeshCache& cache, const std::vector<Index>& face_cluster);

//! Seeds for every unassigned region of at least min_region_area: one per region, or, when
//! spacing_area > 0, about region area / spacing_area of them by farthest-point sampling.
std::vector<Face> find_seeds(const MeshCache& cache, const std::vector<Index>& face_cluster,
                             double min_region_area, double spacing_area);

}  // namespace rectatlas::cluster::detail
