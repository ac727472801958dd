#include <rectatlas/mesh/polygon_mesh.h>

namespace rectatlas {

TriangulatedPolygons triangulate(const PolygonMesh& mesh) {
  std::vector<std::uint32_t> faces_at(mesh.num_vertices(), 0);
  for (const std::uint32_t v : mesh.face_vertices) ++faces_at[v];
  TriangulatedPolygons out;
  out.positions = mesh.positions;
  out.triangles.reserve(mesh.face_vertices.size());
  out.face_of_triangle.reserve(mesh.face_vertices.size());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto v = mesh.face(f);
    const std::size_t n = v.size();
    const auto face = static_cast<Index>(f);
    if (n > 4) {
      // A fan from a centre: merged polygons may share a chain of sides, and a fan from a corner
      // could then give two of them the same diagonal.
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const std::uint32_t c : v) centre += mesh.positions[c];
      const auto mid = static_cast<Index>(out.positions.size());
      out.positions.push_back(centre / static_cast<double>(n));
      for (std::size_t c = 0; c < n; ++c) {
        out.triangles.push_back({mid, v[c], v[(c + 1) % n]});
        out.face_of_triangle.push_back(face);
      }
      continue;
    }
    // A triangle or quad is a fan from its corner with fewest faces: two quads around a vertex
    // of valence 2 share two sides, and a fan from either shared neighbour would give both the
    // same diagonal.
    std::size_t apex = 0;
    for (std::size_t c = 1; c < n; ++c)
      if (faces_at[v[c]] < faces_at[v[apex]]) apex = c;
    for (std::size_t c = 2; c < n; ++c) {
      out.triangles.push_back({v[apex], v[(apex + c - 1) % n], v[(apex + c) % n]});
      out.face_of_triangle.push_back(face);
    }
  }
  return out;
}

}  // namespace rectatlas
