#pragma once
//! \file geometry.h
//! \brief Geometric quantities of a Mesh: areas, normals, angles, curvature, bounds, statistics.

#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace rectatlas::mesh {

//! The unsigned angle between a and b in [0, π], accurate near 0 and near π too: atan2 of
//! |a × b| and a · b, where acos of the normalized dot product loses half the digits.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

//! The angle at corner p of triangle (p, q, r): angle_between(q - p, r - p).
inline double corner_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                           const Eigen::Vector3d& r) {
  return angle_between(q - p, r - p);
}

//! Correct (to rounding) at any scale whose area a double holds: coordinates near 1e150 or
//! 1e-150 are measured scaled, where the plain cross product overflows or underflows.
double face_area(const Mesh& mesh, Face f);
//! Unit normal (counter-clockwise orientation); zero for a degenerate face.
Eigen::Vector3d face_normal(const Mesh& mesh, Face f);
double total_area(const Mesh& mesh);
//! Correct at any scale a double holds (coordinates near 1e300 or 1e-300 too).
double edge_length(const Mesh& mesh, Edge e);
//! The longest of a face's three edges.
double longest_edge(const Mesh& mesh, Face f);
//! The mean over the faces of longest_edge(); 0 for a mesh without faces.
double mean_longest_edge(const Mesh& mesh);

//! Area-and-angle weighted unit vertex normals (zero for isolated vertices), one per vertex.
std::vector<Eigen::Vector3d> vertex_normals(const Mesh& mesh);

//! Signed dihedral angle at an interior edge, in radians: 0 when flat, positive where convex;
//! 0 on boundary edges.
double dihedral_angle(const Mesh& mesh, Edge e);

//! Discrete Gaussian curvature per vertex: angle defect (2π − Σ angles, or π − Σ on the boundary)
//! divided by the vertex's barycentric area (a third of its faces' areas).
std::vector<double> gaussian_curvature(const Mesh& mesh);
//! Discrete mean curvature magnitude per vertex: Σ over edges of |dihedral| · length / 4,
//! divided by the barycentric area. Large on creases and tips; 0 on planes.
std::vector<double> mean_curvature(const Mesh& mesh);

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  //! |max - min|, correct at any scale a double holds (coordinates near 1e300 or 1e-300 too).
  double diagonal() const;
};
//! Box of the vertices that belong to a face (all vertices if none does).
BoundingBox bounding_box(const Mesh& mesh);

struct EdgeLengthStats {
  double min = 0.0;
  double max = 0.0;
  double mean = 0.0;
  double median = 0.0;
};
EdgeLengthStats edge_length_stats(const Mesh& mesh);

}  // namespace rectatlas::mesh
