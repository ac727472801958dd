#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/mesh.h>

#include <fmt/format.h>

#include "mesh/edge_table.h"

namespace rectatlas {

Mesh::Mesh(const Mesh& other)
    : positions_(other.positions_),
      vertex_halfedge_(other.vertex_halfedge_),
      halfedge_to_(other.halfedge_to_),
      halfedge_next_(other.halfedge_next_),
      halfedge_prev_(other.halfedge_prev_),
      halfedge_face_(other.halfedge_face_),
      face_halfedge_(other.face_halfedge_) {}

Mesh& Mesh::operator=(const Mesh& other) {
  if (this != &other) *this = Mesh(other);
  return *this;
}

Mesh Mesh::from_triangles(std::vector<Eigen::Vector3d> positions,
                          std::span<const std::array<Index, 3>> triangles) {
  const std::size_t nv = positions.size();
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    for (Index v : tri)
      if (v >= nv)
        throw InputError(
            "", 0, fmt::format("triangle {}", t),
            fmt::format("vertex index {} out of range (the mesh has {} vertices)", v, nv));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InputError("", 0, fmt::format("triangle {}", t), "repeats a vertex");
  }

  const detail::EdgeTable table = detail::build_edge_table(triangles, nv);
  Mesh mesh;
  mesh.positions_ = std::move(positions);
  const std::size_t ne = table.num_edges();
  mesh.halfedge_to_.resize(2 * ne);
  mesh.halfedge_face_.assign(2 * ne, kInvalidIndex);
  mesh.halfedge_next_.assign(2 * ne, kInvalidIndex);
  mesh.halfedge_prev_.assign(2 * ne, kInvalidIndex);
  mesh.face_halfedge_.resize(triangles.size());
  mesh.vertex_halfedge_.assign(nv, kInvalidIndex);

  // corner_halfedge[3t + k] is the half-edge of corner-edge k of triangle t.
  std::vector<Index> corner_halfedge(3 * triangles.size());
  for (std::size_t e = 0; e < ne; ++e) {
    const auto inc = table.edge(e);
    const Index c0 = inc[0];
    const Index h0 = static_cast<Index>(2 * e);
    if (inc.size() > 2 || (inc.size() == 2 && detail::edge_from(triangles, inc[1]) ==
                                                  detail::edge_from(triangles, c0)))
      throw InputError("", 0, fmt::format("triangle {}", inc[1] / 3),
                       fmt::format("edge ({}, {}) is non-manifold or inconsistently oriented "
                                   "({} triangles use it)",
                                   detail::edge_from(triangles, c0), detail::edge_to(triangles, c0),
                                   inc.size()));
    mesh.halfedge_to_[h0] = detail::edge_to(triangles, c0);
    mesh.halfedge_to_[h0 + 1] = detail::edge_from(triangles, c0);
    corner_halfedge[c0] = h0;
    if (inc.size() == 2) corner_halfedge[inc[1]] = h0 + 1;
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Index h[3] = {corner_halfedge[3 * t], corner_halfedge[3 * t + 1],
                        corner_halfedge[3 * t + 2]};
    // halfedge(f) runs from corner 0 to corner 1, so vertices(f) lists the triangle as given.
    mesh.face_halfedge_[t] = h[0];
    for (int k = 0; k < 3; ++k) {
      mesh.halfedge_face_[h[k]] = static_cast<Index>(t);
      mesh.halfedge_next_[h[k]] = h[(k + 1) % 3];
      mesh.halfedge_prev_[h[k]] = h[(k + 2) % 3];
      mesh.vertex_halfedge_[triangles[t][k]] = h[k];
    }
  }
  // Boundary half-edges: each vertex may have at most one outgoing one (else it is a bow-tie).
  for (Index h = 0; h < mesh.halfedge_to_.size(); ++h) {
    if (mesh.halfedge_face_[h] != kInvalidIndex) continue;
    const Index from = mesh.halfedge_to_[h ^ 1U];
    const Index current = mesh.vertex_halfedge_[from];
    if (current != kInvalidIndex && mesh.halfedge_face_[current] == kInvalidIndex)
      throw InputError("", 0, fmt::format("vertex {}", from),
                       "is non-manifold (more than one boundary fan meets there)");
    mesh.vertex_halfedge_[from] = h;
  }
  for (Index h = 0; h < mesh.halfedge_to_.size(); ++h) {
    if (mesh.halfedge_face_[h] != kInvalidIndex) continue;
    const Index next = mesh.vertex_halfedge_[mesh.halfedge_to_[h]];
    mesh.halfedge_next_[h] = next;
    mesh.halfedge_prev_[next] = h;
  }
  // A vertex whose fan does not reach all its outgoing half-edges has several fans.
  std::vector<Index> outgoing(nv, 0);
  for (Index h = 0; h < mesh.halfedge_to_.size(); ++h) ++outgoing[mesh.halfedge_to_[h ^ 1U]];
  for (Vertex v : mesh.vertices())
    if (mesh.valence(v) != outgoing[v.idx()])
      throw InputError("", 0, fmt::format("vertex {}", v.idx()),
                       "is non-manifold (several fans of triangles meet only there)");
  return mesh;
}

std::size_t Mesh::valence(Vertex v) const {
  std::size_t n = 0;
  for_each_outgoing(v, [&](Halfedge) { ++n; });
  return n;
}

Halfedge Mesh::find_halfedge(Vertex a, Vertex b) const {
  Halfedge found;
  for_each_outgoing(a, [&](Halfedge h) {
    if (to_vertex(h) == b) found = h;
  });
  return found;
}

std::size_t Mesh::memory_bytes() const {
  return positions_.capacity() * sizeof(Eigen::Vector3d) +
         (vertex_halfedge_.capacity() + halfedge_to_.capacity() + halfedge_next_.capacity() +
          halfedge_prev_.capacity() + halfedge_face_.capacity() + face_halfedge_.capacity()) *
             sizeof(Index);
}

}  // namespace rectatlas
