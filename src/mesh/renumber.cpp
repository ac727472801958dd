#include <rectatlas/mesh/renumber.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>

namespace rectatlas::mesh::detail {

Renumbered renumber(const Mesh& mesh, std::span<const Index> order, bool renumber_vertices) {
  Renumbered r;
  const std::size_t nf = mesh.num_faces(), nv = mesh.num_vertices();
  r.face_source.assign(order.begin(), order.end());
  r.new_face.assign(nf, kInvalidIndex);
  for (Index g = 0; g < nf; ++g) r.new_face[order[g]] = g;
  r.new_vertex.assign(nv, kInvalidIndex);
  r.vertex_source.reserve(nv);
  if (renumber_vertices) {
    for (Index f : order)
      for (Vertex v : mesh.vertices(Face(f)))
        if (r.new_vertex[v.idx()] == kInvalidIndex) {
          r.new_vertex[v.idx()] = static_cast<Index>(r.vertex_source.size());
          r.vertex_source.push_back(v.idx());
        }
  }
  for (Index v = 0; v < nv; ++v)
    if (r.new_vertex[v] == kInvalidIndex) {
      r.new_vertex[v] = static_cast<Index>(r.vertex_source.size());
      r.vertex_source.push_back(v);
    }
  std::vector<Eigen::Vector3d> positions(nv);
  for (Index w = 0; w < nv; ++w) positions[w] = mesh.position(Vertex(r.vertex_source[w]));
  std::vector<std::array<Index, 3>> triangles(nf);
  for (Index g = 0; g < nf; ++g) {
    const auto vs = mesh.vertices(Face(order[g]));
    triangles[g] = {r.new_vertex[vs[0].idx()], r.new_vertex[vs[1].idx()],
                    r.new_vertex[vs[2].idx()]};
  }
  r.mesh = Mesh::from_triangles(std::move(positions), triangles);
  return r;
}

std::vector<Index> spatial_order(const Mesh& mesh) {
  const std::size_t nf = mesh.num_faces();
  std::vector<Eigen::Vector3d> c(nf);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    c[f.idx()] = (mesh.position(vs[0]) + mesh.position(vs[1]) + mesh.position(vs[2])) / 3.0;
    lo = lo.cwiseMin(c[f.idx()]);
    hi = hi.cwiseMax(c[f.idx()]);
  }
  // 21 bits per axis: one 64-bit key interleaving x, y, z.
  constexpr double kCells = (1 << 21) - 1;
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-300));
  const auto spread = [](std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::uint64_t> key(nf);
  for (Index f = 0; f < nf; ++f) {
    std::uint64_t k = 0;
    for (int a = 0; a < 3; ++a) {
      // Written so that a NaN coordinate lands at 0 rather than in an undefined conversion.
      const double t = (c[f][a] - lo[a]) / extent[a];
      const double u = t > 0.0 ? std::min(t, 1.0) : 0.0;
      k |= spread(static_cast<std::uint64_t>(u * kCells)) << a;
    }
    key[f] = k;
  }
  std::vector<Index> order(nf);
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key[a] < key[b]; });
  return order;
}

}  // namespace rectatlas::mesh::detail
