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

namespace {

// The advancing front of find_seeds() over the unassigned regions, and the seeds it picks.
class SeedFinder {
 public:
  SeedFinder(const MeshCache& cache, const std::vector<Index>& face_cluster)
      : cache_(cache),
        mesh_(cache.mesh),
        face_cluster_(face_cluster),
        region_(unassigned_regions(mesh_, face_cluster, count_)),
        area_(count_, 0.0),
        dist_(mesh_.num_faces(), kInf),
        faces_of_(count_),
        poles_of_(count_) {
    start_front();
    for (std::size_t f = 0; f < region_.size(); ++f)
      if (region_[f] != kInvalidIndex) faces_of_[region_[f]].push_back(static_cast<Index>(f));
    find_poles();
  }

  std::size_t regions() const { return count_; }
  double area(std::size_t r) const { return area_[r]; }
  //! Appends region r's seeds: its poles' first, then by farthest-point sampling.
  void seed_region(std::size_t r, double spacing_area, std::vector<Face>& seeds);

 private:
  void start_front();
  void find_poles();
  //! Seeds region r's poles; returns the faces of their fans.
  std::vector<Index> seed_poles(std::size_t r, std::vector<Face>& seeds) const;
  void fans_as_sources(const std::vector<Index>& fans);
  //! How many seeds region r gets (one without a spacing).
  std::size_t wanted(std::size_t r, double spacing_area) const;
  //! The face of region r the front reaches last.
  Index farthest(std::size_t r) const;
  //! Restarts the front of region r from its seeds so far and the clusters around it.
  void measure_from_seeds(std::size_t r, const std::vector<Face>& seeds, std::size_t first_seed,
                          const std::vector<Index>& fans);
  void add_source(Index f) {
    dist_[f] = 0.0;
    queue_.emplace(0.0, f);
  }

  const MeshCache& cache_;
  const Mesh& mesh_;
  const std::vector<Index>& face_cluster_;
  std::size_t count_ = 0;      // unassigned regions
  std::vector<Index> region_;  // per face, its region
  std::vector<double> area_;   // per region
  std::vector<double> dist_;   // per face, the front's arrival
  MinQueue queue_;
  std::vector<std::vector<Index>> faces_of_;   // per region
  std::vector<std::vector<Vertex>> poles_of_;  // per region
};

// The front starts from the faces next to a feature region: a mesh boundary, a crease or a
// cluster.
void SeedFinder::start_front() {
  std::vector<char> has_source(count_, 0);
  for (Face f : mesh_.faces()) {
    const Index r = region_[f.idx()];
    if (r == kInvalidIndex) continue;
    area_[r] += cache_.area[f.idx()];
    bool source = false;
    for (Halfedge h : mesh_.halfedges(f)) {
      const Face g = mesh_.face(mesh_.opposite(h));
      source = source || !g.is_valid() || face_cluster_[g.idx()] != kInvalidIndex ||
               cache_.feature[mesh_.edge(h).idx()] != 0;
    }
    if (source) {
      add_source(f.idx());
      has_source[r] = 1;
    }
  }
  // A region without any feature (a closed smooth component on its own) starts from its first
  // face; the far side of it is then the seed.
  for (Face f : mesh_.faces()) {
    const Index r = region_[f.idx()];
    if (r != kInvalidIndex && has_source[r] == 0) {
      has_source[r] = 1;
      add_source(f.idx());
    }
  }
  propagate(cache_, face_cluster_, dist_, queue_);
}

// Vertices where many faces meet (the poles of a UV sphere, the centre of a fanned disc): a
// border through one cuts its fan into thin wedges whose apex Phase II opens onto a side or a
// corner of a rectangle, and the wedges collapse and are split again and again (a flat disc
// fanned from its centre: 13 charts at SE 0.03 with 256 spokes, 215 at SE 0.000 with 1000;
// one chart at 0.87 with the seed). Each such fan lying in one region gets a seed first, on its
// lowest face, and the fan's faces count as sources of the front, so that no other seed lands
// on it and one cluster can take it whole.
void SeedFinder::find_poles() {
  for (Vertex v : cache_.poles) {
    Index in = kInvalidIndex;
    bool one_region = true;
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      const Face f = mesh_.face(h);
      if (!f.is_valid()) return;
      const Index r = region_[f.idx()];
      one_region = one_region && r != kInvalidIndex && (in == kInvalidIndex || r == in);
      in = r;
    });
    if (one_region && in != kInvalidIndex) poles_of_[in].push_back(v);
  }
}

std::vector<Index> SeedFinder::seed_poles(std::size_t r, std::vector<Face>& seeds) const {
  std::vector<Index> fans, fan;
  for (Vertex v : poles_of_[r]) {
    fan.clear();
    mesh_.for_each_outgoing(v, [&](Halfedge h) {
      if (mesh_.face(h).is_valid()) fan.push_back(mesh_.face(h).idx());
    });
    // A pole next to another one already seeded shares faces with its fan: one seed for both.
    if (std::any_of(fan.begin(), fan.end(),
                    [&](Index f) { return std::find(fans.begin(), fans.end(), f) != fans.end(); }))
      continue;
    seeds.push_back(Face(*std::min_element(fan.begin(), fan.end())));
    fans.insert(fans.end(), fan.begin(), fan.end());
  }
  return fans;
}

void SeedFinder::fans_as_sources(const std::vector<Index>& fans) {
  for (Index f : fans) add_source(f);
  propagate(cache_, face_cluster_, dist_, queue_);
}

std::size_t SeedFinder::wanted(std::size_t r, double spacing_area) const {
  // A region of few large faces (a low-poly mesh: a 10 × 1 × 1 box is 12 triangles) would
  // get a seed on every face, and clusters never merge: at least kFacesPerSeed faces a seed.
  if (!(spacing_area > 0.0)) return 1;
  return std::max<std::size_t>(
      1, std::min(static_cast<std::size_t>(std::floor(area_[r] / spacing_area)),
                  faces_of_[r].size() / kFacesPerSeed));
}

Index SeedFinder::farthest(std::size_t r) const {
  Index best = kInvalidIndex;
  for (Index f : faces_of_[r])
    if (best == kInvalidIndex || dist_[f] > dist_[best]) best = f;
  return best;
}

// Every face of the region touches a mesh boundary or a crease (a strip one or two faces
// wide), so the front from the features reaches all of them at once and would give the
// region one seed however long it is: measure from its seeds and the clusters instead.
void SeedFinder::measure_from_seeds(std::size_t r, const std::vector<Face>& seeds,
                                    std::size_t first_seed, const std::vector<Index>& fans) {
  for (Index f : faces_of_[r]) {
    bool next_to_cluster = false;
    for (Halfedge h : mesh_.halfedges(Face(f))) {
      const Face g = mesh_.face(mesh_.opposite(h));
      next_to_cluster =
          next_to_cluster || (g.is_valid() && face_cluster_[g.idx()] != kInvalidIndex);
    }
    dist_[f] = next_to_cluster ? 0.0 : kInf;
    if (next_to_cluster) queue_.emplace(0.0, f);
  }
  for (std::size_t i = first_seed; i < seeds.size(); ++i) add_source(seeds[i].idx());
  fans_as_sources(fans);
}

void SeedFinder::seed_region(std::size_t r, double spacing_area, std::vector<Face>& seeds) {
  const std::size_t first_seed = seeds.size();
  const std::vector<Index> fans = seed_poles(r, seeds);
  if (!fans.empty()) fans_as_sources(fans);
  const std::size_t n = wanted(r, spacing_area);
  bool from_seeds = false;
  // With a pole's seed placed, every further seed must lie off the fans.
  const std::size_t s0 = fans.empty() ? 0 : 1;
  for (std::size_t s = s0; s < n + s0; ++s) {
    // Farthest-point sampling: the face the front reaches last, then restart from it.
    Index best = farthest(r);
    if (best != kInvalidIndex && s > 0 && !(dist_[best] > 0.0) && !from_seeds) {
      from_seeds = true;
      measure_from_seeds(r, seeds, first_seed, fans);
      best = farthest(r);
    }
    if (best == kInvalidIndex || (s > 0 && !(dist_[best] > 0.0))) break;
    seeds.push_back(Face(best));
    add_source(best);
    propagate(cache_, face_cluster_, dist_, queue_);
  }
}

}  // namespace

std::vector<Face> find_seeds(const MeshCache& cache, const std::vector<Index>& face_cluster,
                             double min_region_area, double spacing_area) {
  SeedFinder finder(cache, face_cluster);
  std::vector<Face> seeds;
  for (std::size_t r = 0; r < finder.regions(); ++r)
    if (!(finder.area(r) < min_region_area)) finder.seed_region(r, spacing_area, seeds);
  return seeds;
}

}  // namespace rectatlas::cluster::detail
