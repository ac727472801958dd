#pragma once
// A clustering carried between two numberings of the same triangles (mesh/renumber.h).

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <span>

namespace rectatlas::cluster::detail {

// The clustering c of `from` on `to`, where face f of `from` is face face_to[f] of `to` with
// the same corner order and vertex v is vertex vertex_to[v]. Cluster face lists come sorted.
Clustering carry(const Mesh& from, const Clustering& c, const Mesh& to,
                 std::span<const Index> face_to, std::span<const Index> vertex_to);

}  // namespace rectatlas::cluster::detail
