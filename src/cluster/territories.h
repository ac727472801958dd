#pragma once
// Splitting one k-means step of §4.4–§4.5 into two growths that run side by side: the clusters
// fall into two groups by where their centre faces lie, and each group regrows in its own
// territory, the other group's faces of the previous step standing still as its neighbours.

#include "cluster/growth.h"

namespace rectatlas::cluster::detail {

struct Territories {
  std::vector<std::uint8_t> cluster_group;  //!< per cluster: 0 or 1
  std::vector<std::uint8_t> face_group;     //!< per face: the group that may take it
};

//! Clusters are split at the face-weighted median of their centre faces' coordinate along
//! `axis` (0–2) of the mesh; an assigned face belongs to its cluster's group, an unassigned one
//! to the group that reaches it first by face steps (ties: the lower face index first); a
//! cluster then takes the group of its centre face's territory.
Territories split_territories(const MeshCache& cache, const std::vector<Index>& face_cluster,
                              const std::vector<Face>& centre_faces, int axis);

}  // namespace rectatlas::cluster::detail
