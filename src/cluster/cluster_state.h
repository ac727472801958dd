#pragma once
// The clustering as the passes after the final growth read and edit it: the border
// straightening, the junction moves, the merging of small clusters and the smoothing.

#include <rectatlas/cluster/cluster.h>

#include <cstdint>
#include <vector>

#include "cluster/growth.h"

namespace rectatlas::cluster::detail {

//! Views of the growth's arrays, which the passes change in place. The seams stay as the growth
//! cut them: every pass leaves a seamed cluster alone.
struct ClusterState {
  const MeshCache& cache;
  std::vector<Index>& face_cluster;        //!< per face, its cluster
  std::vector<Uv3>& uv;                    //!< per face, its flattening in its cluster's frame
  const std::vector<std::uint8_t>& seam;   //!< per edge
  std::vector<std::uint8_t>& by_criteria;  //!< per face: admitted under the criteria (§4.3)
  const Mesh& mesh() const { return cache.mesh; }
};

}  // namespace rectatlas::cluster::detail
