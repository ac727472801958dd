#include "cluster/lattice_seeds.h"

#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/topology.h>

#include <Eigen/Geometry>

#include <cmath>
#include <deque>
#include <unordered_map>

namespace rectatlas::cluster::detail {
namespace {

struct Site {
  Face face;
  Eigen::Vector3d point;
  Eigen::Vector3d direction;  // one of the field's directions at the site
};

// Kept sites in cells of the keep distance, to find the near ones.
class SiteGrid {
 public:
  explicit SiteGrid(double cell) : cell_(cell) {}
  bool near(const Eigen::Vector3d& p, double radius) const {
    const auto c = cell_of(p);
    for (long i = -1; i <= 1; ++i)
      for (long j = -1; j <= 1; ++j)
        for (long k = -1; k <= 1; ++k) {
          const auto it = cells_.find(key(c[0] + i, c[1] + j, c[2] + k));
          if (it == cells_.end()) continue;
          for (const Eigen::Vector3d& q : it->second)
            if ((q - p).squaredNorm() < radius * radius) return true;
        }
    return false;
  }
  void add(const Eigen::Vector3d& p) {
    const auto c = cell_of(p);
    cells_[key(c[0], c[1], c[2])].push_back(p);
  }

 private:
  std::array<long, 3> cell_of(const Eigen::Vector3d& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)),
            static_cast<long>(std::floor(p.y() / cell_)),
            static_cast<long>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t key(long i, long j, long k) {
    const auto m = [](long v) { return static_cast<std::uint64_t>(v) & 0x1fffffULL; };
    return (m(i) << 42U) | (m(j) << 21U) | m(k);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Eigen::Vector3d>> cells_;
};

}  // namespace

std::vector<Face> lattice_seeds(const MeshCache& cache, const CrossField& field,
                                const std::vector<Index>& face_cluster, double spacing) {
  const Mesh& mesh = cache.mesh;
  std::vector<Face> out;
  if (!(spacing > 0.0)) return out;
  const double keep = 0.6 * spacing;
  SiteGrid grid(keep);
  std::vector<std::uint8_t> seeded(mesh.num_faces(), 0);
  // Each component gets its own lattice, from its first unassigned face.
  const mesh::Components components = mesh::connected_components(mesh);
  std::vector<std::uint8_t> started(components.count, 0);
  for (Face start : mesh.faces()) {
    const Index component = components.face_component[start.idx()];
    if (started[component] != 0 || face_cluster[start.idx()] != kInvalidIndex) continue;
    started[component] = 1;
    if (field.direction[start.idx()].isZero()) continue;
    std::deque<Site> queue;
    queue.push_back({start, cache.centroid[start.idx()], field.direction[start.idx()]});
    grid.add(queue.back().point);
    while (!queue.empty()) {
      const Site s = queue.front();
      queue.pop_front();
      if (face_cluster[s.face.idx()] == kInvalidIndex && seeded[s.face.idx()] == 0) {
        seeded[s.face.idx()] = 1;
        out.push_back(s.face);
      }
      const Eigen::Vector3d across = mesh::face_normal(mesh, s.face).cross(s.direction);
      for (const Eigen::Vector3d& d : {Eigen::Vector3d(s.direction), across,
                                       Eigen::Vector3d(-s.direction), Eigen::Vector3d(-across)}) {
        const Walk w = walk_straight(cache, s.face, s.point, d, spacing);
        if (!w.ok || grid.near(w.point, keep) || field.direction[w.face.idx()].isZero()) continue;
        grid.add(w.point);
        queue.push_back({w.face, w.point, nearest_direction(cache, field, w.face, w.direction)});
      }
    }
  }
  return out;
}

}  // namespace rectatlas::cluster::detail
