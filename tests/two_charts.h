#pragma once
// A known Phase I result for the tests of Phase II: a mesh cut into two charts by a rule on the
// face centroids, each face flattened by a given map of its corners.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/mesh.h>

#include <array>

namespace rectatlas::test {

//! side(centroid) is 0 or 1, the face's chart; flatten(position, chart) its corners' coordinates.
//! Each cluster gets its faces, area and bounding box in those coordinates.
template <class Side, class Flatten>
cluster::Clustering two_charts(const Mesh& mesh, Side side, Flatten flatten) {
  cluster::Clustering c;
  c.clusters.resize(2);
  c.edge_seam.assign(mesh.num_edges(), 0);
  c.by_criteria.assign(mesh.num_faces(), 1);
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (Vertex v : vs) centroid += mesh.position(v) / 3.0;
    const Index k = side(centroid);
    std::array<Eigen::Vector2d, 3> uv;
    for (int j = 0; j < 3; ++j) uv[j] = flatten(mesh.position(vs[j]), k);
    c.face_cluster.push_back(k);
    c.corner_uv.push_back(uv);
    c.clusters[k].faces.push_back(f);
    c.clusters[k].area += mesh::face_area(mesh, f);
  }
  for (cluster::Cluster& k : c.clusters) {
    if (k.faces.empty()) continue;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
    for (Face f : k.faces)
      for (const Eigen::Vector2d& u : c.corner_uv[f.idx()]) {
        lo = lo.cwiseMin(u);
        hi = hi.cwiseMax(u);
      }
    k.frame.centre_face = k.faces[k.faces.size() / 2];
    k.extent = hi - lo;
    k.rectangularity = k.area / (k.extent.x() * k.extent.y());
  }
  return c;
}

}  // namespace rectatlas::test
