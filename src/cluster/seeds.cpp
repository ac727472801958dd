#include "cluster/seeds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace rectatlas::cluster::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kFacesPerSeed = 16;

// Connected regions of unassigned faces (through edges), numbered in face order.
std::vector<Index> unassigned_regions(const Mesh& mesh, const std::vector<Index>& face_cluster,
                                      std::size_t& count) {
  std::vector<Index> region(mesh.num_faces(), kInvalidIndex);
  std::vector<Face> stack;
  count = 0;
  for (Face seed : mesh.faces()) {
    if (face_cluster[seed.idx()] != kInvalidIndex || region[seed.idx()] != kInvalidIndex) continue;
    const auto r = static_cast<Index>(count++);
    region[seed.idx()] = r;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Face f = stack.back();
      stack.pop_back();
      for (Halfedge h : mesh.halfedges(f)) {
        const Face g = mesh.face(mesh.opposite(h));
        if (g.is_valid() && face_cluster[g.idx()] == kInvalidIndex &&
            region[g.idx()] == kInvalidIndex) {
          region[g.idx()] = r;
          stack.push_back(g);
        }
      }
    }
  }
  return region;
}

using Item = std::pair<double, Index>;
using MinQueue = std::priority_queue<Item, std::vector<Item>, std::greater<>>;

// Dijkstra over unassigned faces, lowering `dist` only where the front arrives earlier.
void propagate(const MeshCache& cache, const std::vector<Index>& face_cluster,
               std::vector<double>& dist, MinQueue& queue) {
  const Mesh& mesh = cache.mesh;
  while (!queue.empty()) {
    const auto [d, fi] = queue.top();
    queue.pop();
    if (d > dist[fi]) continue;
    for (Halfedge h : mesh.halfedges(Face(fi))) {
      const Face g = mesh.face(mesh.opposite(h));
      if (!g.is_valid() || face_cluster[g.idx()] != kInvalidIndex) continue;
      const double nd = d + (cache.centroid[g.idx()] - cache.centroid[fi]).norm();
      if (nd < dist[g.idx()]) {
        dist[g.idx()] = nd;
        queue.emplace(nd, g.idx());
      }
    }
  }
}

}  // namespace

Gaps measure_gaps(const MeshCache& cache, const std::vector<Index>& face_cluster) {
  Gaps gaps;
  const std::vector<Index> region = unassigned_regions(cache.mesh, face_cluster, gaps.regions);
  std::vector<double> area(gaps.regions, 0.0);
  for (std::size_t f = 0; f < region.size(); ++f)
    if (region[f] != kInvalidIndex) area[region[f]] += cache.area[f];
  for (double a : area) {
    gaps.unassigned_area += a;
    gaps.largest_region_area = std::max(gaps.largest_region_area, a);
  }
  return gaps;
}

std::vector<Face> find_seeds(const MeshCache& cache, const std::vector<Index>& face_cluster,
                             double min_region_area, double spacing_area) {
  const Mesh& mesh = cache.mesh;
  std::size_t count = 0;
  const std::vector<Index> region = unassigned_regions(mesh, face_cluster, count);
  std::vector<double> area(count, 0.0);
  std::vector<char> has_source(count, 0);
  std::vector<double> dist(mesh.num_faces(), kInf);
  MinQueue queue;
  for (Face f : mesh.faces()) {
    const Index r = region[f.idx()];
    if (r == kInvalidIndex) continue;
    area[r] += cache.area[f.idx()];
    bool source = false;
    for (Halfedge h : mesh.halfedges(f)) {
      const Face g = mesh.face(mesh.opposite(h));
      source = source || !g.is_valid() || face_cluster[g.idx()] != kInvalidIndex ||
               cache.feature[mesh.edge(h).idx()] != 0;
    }
    if (source) {
      dist[f.idx()] = 0.0;
      queue.emplace(0.0, f.idx());
      has_source[r] = 1;
    }
  }
  // A region without any feature (a closed smooth component on its own) starts from its first
  // face; the far side of it is then the seed.
  for (Face f : mesh.faces()) {
    const Index r = region[f.idx()];
    if (r != kInvalidIndex && has_source[r] == 0) {
      has_source[r] = 1;
      dist[f.idx()] = 0.0;
      queue.emplace(0.0, f.idx());
    }
  }
  propagate(cache, face_cluster, dist, queue);

  std::vector<std::vector<Index>> faces_of(count);
  for (std::size_t f = 0; f < region.size(); ++f)
    if (region[f] != kInvalidIndex) faces_of[region[f]].push_back(static_cast<Index>(f));
  std::vector<Face> seeds;
  for (std::size_t r = 0; r < count; ++r) {
    if (area[r] < min_region_area) continue;
    // A region of few large faces (a low-poly mesh: a 10 × 1 × 1 box is 12 triangles) would
    // get a seed on every face, and clusters never merge: at least kFacesPerSeed faces a seed.
    const std::size_t wanted =
        spacing_area > 0.0
            ? std::max<std::size_t>(
                  1, std::min(static_cast<std::size_t>(std::floor(area[r] / spacing_area)),
                              faces_of[r].size() / kFacesPerSeed))
            : 1;
    const std::size_t first_seed = seeds.size();
    bool from_seeds = false;
    for (std::size_t s = 0; s < wanted; ++s) {
      // Farthest-point sampling: the face the front reaches last, then restart from it.
      const auto farthest = [&] {
        Index best = kInvalidIndex;
        for (Index f : faces_of[r])
          if (best == kInvalidIndex || dist[f] > dist[best]) best = f;
        return best;
      };
      Index best = farthest();
      if (best != kInvalidIndex && s > 0 && !(dist[best] > 0.0) && !from_seeds) {
        // Every face of the region touches a mesh boundary or a crease (a strip one or two faces
        // wide), so the front from the features reaches all of them at once and would give the
        // region one seed however long it is: measure from its seeds and the clusters instead.
        from_seeds = true;
        for (Index f : faces_of[r]) {
          bool next_to_cluster = false;
          for (Halfedge h : mesh.halfedges(Face(f))) {
            const Face g = mesh.face(mesh.opposite(h));
            next_to_cluster =
                next_to_cluster || (g.is_valid() && face_cluster[g.idx()] != kInvalidIndex);
          }
          dist[f] = next_to_cluster ? 0.0 : kInf;
          if (next_to_cluster) queue.emplace(0.0, f);
        }
        for (std::size_t i = first_seed; i < seeds.size(); ++i) {
          dist[seeds[i].idx()] = 0.0;
          queue.emplace(0.0, seeds[i].idx());
        }
        propagate(cache, face_cluster, dist, queue);
        best = farthest();
      }
      if (best == kInvalidIndex || (s > 0 && !(dist[best] > 0.0))) break;
      seeds.push_back(Face(best));
      dist[best] = 0.0;
      queue.emplace(0.0, best);
      propagate(cache, face_cluster, dist, queue);
    }
  }
  return seeds;
}

}  // namespace rectatlas::cluster::detail
