#include "pipeline/canonical_frame.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace rectatlas::detail {
namespace {

// Canonical positions are multiples of this: far above the rounding of a scaled input (about
// 1e-16 of the box), so a snapped position changes only when it is within that of a midpoint
// between two grid values.
constexpr double kGrid = 0x1p-32;

// Divided by the scale's power of two first, so that nothing overflows or underflows.
Eigen::Vector3d canonical(const Eigen::Vector3d& p, const CanonicalFrame& f) {
  const int k = std::ilogb(f.scale);
  const auto down = [k](double x) { return std::ldexp(x, -k); };
  const double s = down(f.scale);
  return {(down(p.x()) - down(f.origin.x())) / s, (down(p.y()) - down(f.origin.y())) / s,
          (down(p.z()) - down(f.origin.z())) / s};
}

Eigen::Vector3d snap(const Eigen::Vector3d& p) {
  return {std::round(p.x() / kGrid) * kGrid, std::round(p.y() / kGrid) * kGrid,
          std::round(p.z() / kGrid) * kGrid};
}

Eigen::Vector3d face_cross(const std::vector<Eigen::Vector3d>& p, const Mesh& mesh, Face f) {
  const auto v = mesh.vertices(f);
  return (p[v[1].idx()] - p[v[0].idx()]).cross(p[v[2].idx()] - p[v[0].idx()]);
}

void scale_clustering(cluster::Clustering& c, double scale) {
  for (auto& uv : c.corner_uv)
    for (Eigen::Vector2d& u : uv) u *= scale;
  for (cluster::Cluster& k : c.clusters) {
    k.area *= scale * scale;
    k.extent *= scale;
  }
}

}  // namespace

CanonicalFrame canonical_frame(const Mesh& mesh) {
  CanonicalFrame f;
  if (mesh.num_vertices() == 0) return f;
  Eigen::Vector3d lo = mesh.position(Vertex(0)), hi = lo;
  for (Vertex v : mesh.vertices()) {
    lo = lo.cwiseMin(mesh.position(v));
    hi = hi.cwiseMax(mesh.position(v));
  }
  f.origin = lo;
  // The box's largest side, halved before the subtraction so that it cannot overflow.
  double half = 0.0;
  for (int k = 0; k < 3; ++k) half = std::max(half, 0.5 * hi[k] - 0.5 * lo[k]);
  f.scale = half > 0.0 && std::isfinite(2.0 * half) ? 2.0 * half : half > 0.0 ? half : 1.0;
  return f;
}

Mesh to_canonical(const Mesh& mesh, CanonicalFrame& frame) {
  Mesh out = mesh;
  std::vector<Eigen::Vector3d> moved(mesh.num_vertices()), snapped(mesh.num_vertices());
  for (Vertex v : mesh.vertices()) {
    moved[v.idx()] = canonical(mesh.position(v), frame);
    snapped[v.idx()] = snap(moved[v.idx()]);
  }
  frame.snapped = true;
  for (Face f : mesh.faces())
    if (!(face_cross(snapped, mesh, f).dot(face_cross(moved, mesh, f)) > 0.0)) {
      frame.snapped = false;
      break;
    }
  const std::vector<Eigen::Vector3d>& p = frame.snapped ? snapped : moved;
  for (Vertex v : out.vertices()) out.position(v) = p[v.idx()];
  return out;
}

cluster::Clustering clustering_to_canonical(cluster::Clustering c, const CanonicalFrame& frame) {
  scale_clustering(c, 1.0 / frame.scale);
  return c;
}

AtlasOptions options_to_canonical(AtlasOptions o, const CanonicalFrame& frame) {
  o.chart.texels_per_unit *= frame.scale;
  return o;
}

void from_canonical(AtlasResult& r, const Mesh& input, const CanonicalFrame& frame) {
  const double l = frame.scale;
  const auto back = [&](Mesh& m) {
    for (Vertex v : m.vertices())
      m.position(v) = v.idx() < input.num_vertices()
                          ? input.position(v)
                          : Eigen::Vector3d(frame.origin + l * m.position(v));
  };
  back(r.mesh);
  back(r.charts.mesh);
  scale_clustering(r.charts.clustering, l);
  for (chart::Segment& s : r.charts.borders.segments) s.length *= l;
  r.charts.gamma /= l;
  r.charts.stats.gamma_choice.gamma /= l;
  r.refine.mean_longest_edge *= l;
  r.refine.chart_radius *= l;
  r.refine.max_edge *= l;
  r.refine.split.longest_left *= l;
}

}  // namespace rectatlas::detail
