#pragma once
// CGAL's geodesic distances on a rectatlas mesh, the references of the geodesics tests and
// benchmark (tests and benchmarks only: the library does not depend on CGAL). Exact polyhedral
// geodesics by Surface_mesh_shortest_path (Xin–Wang), and the heat method of Heat_method_3.

#include <rectatlas/mesh/mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <cstddef>
#include <vector>

namespace rectatlas::test {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

//! The same vertices (same indices) and faces.
inline CgalMesh to_cgal(const Mesh& mesh) {
  CgalMesh out;
  for (Vertex v : mesh.vertices()) {
    const Eigen::Vector3d& p = mesh.position(v);
    out.add_vertex(CgalKernel::Point_3(p.x(), p.y(), p.z()));
  }
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    out.add_face(CgalMesh::Vertex_index(v[0].idx()), CgalMesh::Vertex_index(v[1].idx()),
                 CgalMesh::Vertex_index(v[2].idx()));
  }
  return out;
}

//! Exact geodesic distance from vertex `source` to every vertex.
inline std::vector<double> cgal_exact_distances(const CgalMesh& mesh, std::size_t source) {
  using Traits = CGAL::Surface_mesh_shortest_path_traits<CgalKernel, CgalMesh>;
  CGAL::Surface_mesh_shortest_path<Traits> paths(mesh);
  paths.add_source_point(CgalMesh::Vertex_index(static_cast<CgalMesh::size_type>(source)));
  std::vector<double> out(mesh.number_of_vertices());
  for (CgalMesh::Vertex_index v : mesh.vertices())
    out[v.idx()] = paths.shortest_distance_to_source_points(v).first;
  return out;
}

//! The heat method of CGAL (its default, direct discretization) on one mesh: the factorizations
//! once, then the distance from one vertex at a time.
class CgalHeat {
 public:
  explicit CgalHeat(CgalMesh& mesh)
      : mesh_(mesh),
        map_(mesh.add_property_map<CgalMesh::Vertex_index, double>("v:rectatlas_heat", 0.0).first),
        heat_(mesh) {}
  CgalHeat(const CgalHeat&) = delete;
  CgalHeat& operator=(const CgalHeat&) = delete;
  ~CgalHeat() { mesh_.remove_property_map(map_); }

  std::vector<double> distances(std::size_t source) {
    heat_.clear_sources();
    heat_.add_source(CgalMesh::Vertex_index(static_cast<CgalMesh::size_type>(source)));
    heat_.estimate_geodesic_distances(map_);
    std::vector<double> out(mesh_.number_of_vertices());
    for (CgalMesh::Vertex_index v : mesh_.vertices()) out[v.idx()] = map_[v];
    return out;
  }

 private:
  CgalMesh& mesh_;
  CgalMesh::Property_map<CgalMesh::Vertex_index, double> map_;
  CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<CgalMesh> heat_;
};

}  // namespace rectatlas::test
