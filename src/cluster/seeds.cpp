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
  // Vertices where many faces meet (the poles of a UV sphere, the centre of a fanned disc): a
  // border through one cuts its fan into thin wedges whose apex Phase II opens onto a side or a
  // corner of a rectangle, and the wedges collapse and are split again and again (a flat disc
  // fanned from its centre: 13 charts at SE 0.03 with 256 spokes, 215 at SE 0.000 with 1000;
  // one chart at 0.87 with the seed). Each such fan lying in one region
  // gets a seed first, on its lowest face, and the fan's faces count as sources of the front,
  // so that no other seed lands on it and one cluster can take it whole.
  std::vector<std::vector<Vertex>> poles_of(count);
  for (Vertex v : cache.poles) {
    Index in = kInvalidIndex;
    bool one_region = true;
    mesh.for_each_outgoing(v, [&](Halfedge h) {
      const Face f = mesh.face(h);
      if (!f.is_valid()) return;
      const Index r = region[f.idx()];
      one_region = one_region && r != kInvalidIndex && (in == kInvalidIndex || r == in);
      in = r;
    });
    if (one_region && in != kInvalidIndex) poles_of[in].push_back(v);
  }
  std::vector<Face> seeds;
  for (std::size_t r = 0; r < count; ++r) {
    if (area[r] < min_region_area) continue;
    const std::size_t first_seed = seeds.size();
    std::vector<Index> fans, fan;
    for (Vertex v : poles_of[r]) {
      fan.clear();
      mesh.for_each_outgoing(v, [&](Halfedge h) {
        if (mesh.face(h).is_valid()) fan.push_back(mesh.face(h).idx());
      });
      // A pole next to another one already seeded shares faces with its fan: one seed for both.
      if (std::any_of(fan.begin(), fan.end(), [&](Index f) {
            return std::find(fans.begin(), fans.end(), f) != fans.end();
          }))
        continue;
      seeds.push_back(Face(*std::min_element(fan.begin(), fan.end())));
      fans.insert(fans.end(), fan.begin(), fan.end());
    }
    const auto fans_as_sources = [&] {
      for (Index f : fans) {
        dist[f] = 0.0;
        queue.emplace(0.0, f);
      }
      propagate(cache, face_cluster, dist, queue);
    };
    if (!fans.empty()) fans_as_sources();
    // A region of few large faces (a low-poly mesh: a 10 × 1 × 1 box is 12 triangles) would
    // get a seed on every face, and clusters never merge: at least kFacesPerSeed faces a seed.
    const std::size_t wanted =
        spacing_area > 0.0
            ? std::max<std::size_t>(
                  1, std::min(static_cast<std::size_t>(std::floor(area[r] / spacing_area)),
                              faces_of[r].size() / kFacesPerSeed))
            : 1;
    bool from_seeds = false;
    // With a pole's seed placed, every further seed must lie off the fans.
    const std::size_t s0 = fans.empty() ? 0 : 1;
    for (std::size_t s = s0; s < wanted + s0; ++s) {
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
        fans_as_sources();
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
