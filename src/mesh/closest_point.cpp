#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

namespace rectatlas::mesh {
namespace {

constexpr Index kLeafSize = 4;

ClosestPoint at(const Eigen::Vector3d& p, const Eigen::Vector3d& q, double u, double v, double w) {
  ClosestPoint r;
  r.point = q;
  r.barycentric = {u, v, w};
  r.squared_distance = (p - q).squaredNorm();
  return r;
}

// The parameter t in [0, 1] of the point of segment a + t (b − a) nearest p; 0 for a point.
double segment_parameter(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return 0.0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

// A triangle without a usable normal is its three edges: the region test below divides by
// squared edge lengths and by |ab × ac|², which vanish there.
ClosestPoint closest_on_edges(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double s = segment_parameter(p, a, b);
  const double t = segment_parameter(p, b, c);
  const double u = segment_parameter(p, c, a);
  ClosestPoint best = at(p, a + s * (b - a), 1.0 - s, s, 0.0);
  const ClosestPoint on_bc = at(p, b + t * (c - b), 0.0, 1.0 - t, t);
  if (on_bc.squared_distance < best.squared_distance) best = on_bc;
  const ClosestPoint on_ca = at(p, c + u * (a - c), u, 0.0, 1.0 - u);
  if (on_ca.squared_distance < best.squared_distance) best = on_ca;
  return best;
}

double box_squared_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double below = lo[k] - p[k];
    const double above = p[k] - hi[k];
    const double out = std::max({below, above, 0.0});
    d2 += out * out;
  }
  return d2;
}

double box_squared_distance(const Eigen::Vector3d& p, const std::array<float, 6>& box) {
  double d2 = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double out =
        std::max({static_cast<double>(box[k]) - p[static_cast<Eigen::Index>(k)],
                  p[static_cast<Eigen::Index>(k)] - static_cast<double>(box[k + 3]), 0.0});
    d2 += out * out;
  }
  return d2;
}

// Below this |ab × ac|² is rounding noise of the cross product (relative error ~1e-16), and the
// region test would divide by it.
bool is_degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  return !(ab.cross(ac).squaredNorm() > 1e-28 * ab.squaredNorm() * ac.squaredNorm());
}

// Ericson's Voronoi-region test (Real-Time Collision Detection, §5.1.5): the vertex, edge and
// face regions of the triangle in turn, from dot products only; for a triangle that is not
// is_degenerate().
ClosestPoint closest_on_proper(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return at(p, a, 1.0, 0.0, 0.0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return at(p, b, 0.0, 1.0, 0.0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return at(p, a + v * ab, 1.0 - v, v, 0.0);
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return at(p, c, 0.0, 0.0, 1.0);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return at(p, a + w * ac, 1.0 - w, 0.0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(p, b + w * (c - b), 0.0, 1.0 - w, w);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return closest_on_edges(p, a, b, c);
  const double v = vb / sum, w = vc / sum;
  return at(p, a + v * ab + w * ac, 1.0 - v - w, v, w);
}

}  // namespace

std::vector<std::array<Index, 3>> mesh_triangles(const Mesh& mesh) {
  std::vector<std::array<Index, 3>> t(mesh.num_faces());
  for (Face f : mesh.faces()) {
    const auto v = mesh.vertices(f);
    t[f.idx()] = {v[0].idx(), v[1].idx(), v[2].idx()};
  }
  return t;
}

ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return is_degenerate(a, b, c) ? closest_on_edges(p, a, b, c) : closest_on_proper(p, a, b, c);
}

// Builds the tree in depth-first order: a node, its left subtree, its right subtree. How many
// inner nodes a subtree has follows from its triangle count alone (median splits), so the
// subtrees below the top levels are built in parallel, each into its own range of nodes_, into
// the same tree as one thread builds. The boxes come last, children before parents.
struct TriangleTree::Builder {
  struct Item {
    Eigen::Vector3d centroid;
    Index triangle;
  };
  struct Task {
    Index next, begin, end, parent;  // parent kInvalidIndex: the root
    int side;
  };
  // Subtrees of more triangles than this are split before the parallel loop.
  static constexpr Index kSerialBelow = 8192;

  TriangleTree& tree;
  std::vector<Item> items;
  std::vector<Task> tasks;

  static Index count_inner(Index n) {
    return n <= kLeafSize ? 0 : 1 + count_inner(n / 2) + count_inner(n - n / 2);
  }

  // Reorders items[begin, end) about its median along the longest axis of the centroids' box.
  Index split(Index begin, Index end) {
    Eigen::Vector3d lo = items[begin].centroid, hi = lo;
    for (Index i = begin + 1; i < end; ++i) {
      lo = lo.cwiseMin(items[i].centroid);
      hi = hi.cwiseMax(items[i].centroid);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const Index mid = begin + (end - begin) / 2;
    // The triangle's index breaks ties, so the split is the same on every standard library.
    std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                     [axis](const Item& x, const Item& y) {
                       const double cx = x.centroid[axis], cy = y.centroid[axis];
                       return cx < cy || (cx == cy && x.triangle < y.triangle);
                     });
    return mid;
  }

  void attach(Index parent, int side, Ref child) {
    if (parent == kInvalidIndex)
      tree.root_ = child;
    else
      tree.nodes_[parent].child[static_cast<std::size_t>(side)] = child;
  }

  // The subtree over items[begin, end), its inner nodes from `next` on.
  Ref build(Index& next, Index begin, Index end) {
    if (end - begin <= kLeafSize) return {begin, end - begin};
    const Index node = next++;
    const Index mid = split(begin, end);
    const Ref left = build(next, begin, mid);
    const Ref right = build(next, mid, end);
    tree.nodes_[node].child = {left, right};
    return {node, 0};
  }

  void plan(Index& next, Index begin, Index end, Index parent, int side) {
    if (end - begin <= kSerialBelow) {
      tasks.push_back({next, begin, end, parent, side});
      next += count_inner(end - begin);
      return;
    }
    const Index node = next++;
    attach(parent, side, {node, 0});
    const Index mid = split(begin, end);
    plan(next, begin, mid, node, 0);
    plan(next, mid, end, node, 1);
  }

  void run(int threads) {
    const auto n = static_cast<Index>(items.size());
    tree.nodes_.resize(count_inner(n));
    Index next = 0;
    plan(next, 0, n, kInvalidIndex, 0);
    in_arena(threads, [&] {
      parallel_for(tasks.size(), 1, [&](std::size_t t) {
        Task task = tasks[t];
        attach(task.parent, task.side, build(task.next, task.begin, task.end));
      });
    });
  }
};

namespace {

float round_down(double x) {
  if (x > std::numeric_limits<float>::max()) return std::numeric_limits<float>::max();
  if (x < -std::numeric_limits<float>::max()) return -std::numeric_limits<float>::infinity();
  const auto f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}

float round_up(double x) { return -round_down(-x); }

}  // namespace

void TriangleTree::compute_boxes() {
  // A node's children come after it in nodes_, so backwards every child is done before its
  // parent. Each node's box, exact in double, is kept until its parent has it.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> inner(nodes_.size());
  const auto box_of = [&](Ref r) {
    if (r.count == 0) return inner[r.index];
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (Index i = r.index; i < r.index + r.count; ++i)
      for (const Index v : triangles_[i]) {
        lo = lo.cwiseMin(vertices_[v]);
        hi = hi.cwiseMax(vertices_[v]);
      }
    return std::pair{lo, hi};
  };
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& node = nodes_[i];
    for (std::size_t side = 0; side < 2; ++side) {
      const auto [lo, hi] = box_of(node.child[side]);
      for (int k = 0; k < 3; ++k) {
        node.box[side][static_cast<std::size_t>(k)] = round_down(lo[k]);
        node.box[side][static_cast<std::size_t>(k) + 3] = round_up(hi[k]);
      }
      inner[i].first = side == 0 ? lo : inner[i].first.cwiseMin(lo);
      inner[i].second = side == 0 ? hi : inner[i].second.cwiseMax(hi);
    }
  }
  std::tie(root_min_, root_max_) = box_of(root_);
}

TriangleTree::TriangleTree(TriangleSpans input, int threads) { init(input, threads); }

TriangleTree::TriangleTree(const Mesh& mesh, int threads) {
  if (mesh.num_faces() == 0) throw UsageError("TriangleTree: the mesh has no faces");
  const std::vector<std::array<Index, 3>> t = mesh_triangles(mesh);
  init({mesh.positions(), t}, threads);
}

void TriangleTree::init(TriangleSpans input, int threads) {
  if (input.triangles.empty()) throw UsageError("TriangleTree: triangles is empty");
  if (input.triangles.size() >= kInvalidIndex)
    throw UsageError(fmt::format("TriangleTree: {} triangles; at most {} fit 32-bit indices",
                                 input.triangles.size(), kInvalidIndex - 1));
  const std::size_t n = input.triangles.size();
  Builder b{*this, std::vector<Builder::Item>(n), {}};
  const auto& pos = input.positions;
  for (std::size_t t = 0; t < n; ++t) {
    for (const Index v : input.triangles[t]) {
      if (v >= pos.size())
        throw UsageError(fmt::format(
            "TriangleTree: triangle {} has vertex index {}, out of range of positions ({})", t, v,
            pos.size()));
      if (!pos[v].allFinite())
        throw UsageError(
            fmt::format("TriangleTree: positions[{}] (of triangle {}) is not finite", v, t));
    }
    const auto& tri = input.triangles[t];
    b.items[t] = {(pos[tri[0]] + pos[tri[1]] + pos[tri[2]]) / 3.0, static_cast<Index>(t)};
  }
  b.run(threads);
  // The vertices are renumbered in the order the leaves first use them, so a leaf's corners lie
  // together in memory, each stored once.
  std::vector<Index> renumbered(pos.size(), kInvalidIndex);
  triangles_.resize(n);
  original_.resize(n);
  degenerate_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    original_[i] = b.items[i].triangle;
    for (std::size_t k = 0; k < 3; ++k) {
      const Index v = input.triangles[original_[i]][k];
      if (renumbered[v] == kInvalidIndex) {
        renumbered[v] = static_cast<Index>(vertices_.size());
        vertices_.push_back(pos[v]);
      }
      triangles_[i][k] = renumbered[v];
    }
    const auto& t = triangles_[i];
    degenerate_[i] = is_degenerate(vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]) ? 1 : 0;
  }
  compute_boxes();
}

ClosestPoint TriangleTree::closest(const Eigen::Vector3d& p, double max_squared_distance) const {
  Index leaf_position = kInvalidIndex;
  return search(p, max_squared_distance, leaf_position);
}

ClosestPoint TriangleTree::at_leaf_position(const Eigen::Vector3d& p, Index i) const {
  const Eigen::Vector3d &a = vertices_[triangles_[i][0]], &b = vertices_[triangles_[i][1]],
                        &c = vertices_[triangles_[i][2]];
  ClosestPoint q =
      degenerate_[i] != 0 ? closest_on_edges(p, a, b, c) : closest_on_proper(p, a, b, c);
  q.triangle = original_[i];
  return q;
}

void TriangleTree::squared_distances(std::span<const Eigen::Vector3d> points, std::span<double> out,
                                     int threads) const {
  if (out.size() != points.size())
    throw UsageError(fmt::format("TriangleTree::squared_distances: {} points but out holds {}",
                                 points.size(), out.size()));
  in_arena(threads, [&] {
    parallel_for_chunks(
        std::size_t{0}, points.size(), 256, [&](std::size_t begin, std::size_t end) {
          Index hint = kInvalidIndex;
          for (std::size_t i = begin; i < end; ++i) {
            // The bound is the hint's own distance, computed as the search computes it, so the
            // search finds that triangle or a nearer one: the minimum is the same as without it.
            const double bound = hint == kInvalidIndex
                                     ? std::numeric_limits<double>::infinity()
                                     : at_leaf_position(points[i], hint).squared_distance;
            out[i] = search(points[i], bound, hint).squared_distance;
          }
        });
  });
}

ClosestPoint TriangleTree::search(const Eigen::Vector3d& p, double max_squared_distance,
                                  Index& leaf_position) const {
  ClosestPoint best;
  if (!p.allFinite()) return best;
  best.squared_distance = max_squared_distance;
  struct Entry {
    Ref ref;
    double d2;
  };
  // Median splits keep the depth at log2(n / 4) + 1, and the stack holds at most one entry per
  // level and one more: 64 hold any 32-bit count.
  std::array<Entry, 64> stack;
  std::size_t top = 0;
  const double root = box_squared_distance(p, root_min_, root_max_);
  if (root <= best.squared_distance) stack[top++] = {root_, root};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > best.squared_distance) continue;
    if (e.ref.count > 0) {
      for (Index i = e.ref.index; i < e.ref.index + e.ref.count; ++i) {
        const ClosestPoint q = at_leaf_position(p, i);
        if (q.squared_distance < best.squared_distance ||
            (!best.found() && q.squared_distance <= best.squared_distance)) {
          best = q;
          leaf_position = i;
        }
      }
      continue;
    }
    const Node& node = nodes_[e.ref.index];
    const double d0 = box_squared_distance(p, node.box[0]);
    const double d1 = box_squared_distance(p, node.box[1]);
    // The nearer child goes on top, so it is searched first and its best prunes the other.
    const std::size_t near = d0 <= d1 ? 0 : 1, far = 1 - near;
    const double d_near = near == 0 ? d0 : d1, d_far = near == 0 ? d1 : d0;
    if (d_far <= best.squared_distance) stack[top++] = {node.child[far], d_far};
    if (d_near <= best.squared_distance) stack[top++] = {node.child[near], d_near};
  }
  return best;
}

}  // namespace rectatlas::mesh
