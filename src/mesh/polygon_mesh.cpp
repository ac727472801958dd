#include <rectatlas/mesh/polygon_mesh.h>

namespace rectatlas {

std::vector<std::array<Index, 3>> fan_triangles(const PolygonMesh& mesh) {
  std::vector<std::array<Index, 3>> triangles;
  triangles.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face(f);
    for (std::size_t c = 2; c < v.size(); ++c) triangles.push_back({v[0], v[c - 1], v[c]});
  }
  return triangles;
}

}  // namespace rectatlas
