#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/param/embedding.h>

#include <Eigen/Geometry>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <rectatlas/param/embedding_system.h>

namespace rectatlas::param {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string vertex_name(std::size_t i, Vertex v) {
  return "boundary[" + std::to_string(i) + "] (vertex " + std::to_string(v.idx()) + ")";
}

// Validates the topology: the list is the mesh's one boundary loop in face order, and the mesh
// is a connected disk. Returns per vertex its boundary position or kInvalidIndex.
std::vector<Index> check_boundary(const Mesh& disk, std::span<const Vertex> boundary) {
  const std::size_t nv = disk.num_vertices();
  const std::size_t n = boundary.size();
  std::vector<Index> slot(nv, kInvalidIndex);
  for (std::size_t i = 0; i < n; ++i) {
    const Vertex v = boundary[i];
    if (!v.is_valid() || v.idx() >= nv) {
      throw UsageError("embed_disk: " + vertex_name(i, v) + " is out of range (" +
                       std::to_string(nv) + " vertices)");
    }
    if (slot[v.idx()] != kInvalidIndex) {
      throw UsageError("embed_disk: " + vertex_name(i, v) + " repeats boundary[" +
                       std::to_string(slot[v.idx()]) + "]");
    }
    if (disk.is_isolated(v) || !disk.is_boundary(v)) {
      throw UsageError("embed_disk: " + vertex_name(i, v) + " is not on the mesh boundary");
    }
    slot[v.idx()] = static_cast<Index>(i);
  }
  // A boundary vertex's halfedge() is its outgoing boundary half-edge, which runs against the
  // face order; so the face-order successor of boundary[i] is the vertex whose boundary
  // half-edge points back at boundary[i].
  for (std::size_t i = 0; i < n; ++i) {
    const Vertex next = boundary[(i + 1) % n];
    if (disk.to_vertex(disk.halfedge(next)) != boundary[i]) {
      const bool reversed = disk.to_vertex(disk.halfedge(boundary[i])) == next;
      throw UsageError("embed_disk: " + vertex_name(i, boundary[i]) + " and " +
                       vertex_name((i + 1) % n, next) +
                       (reversed ? " are in clockwise order; the loop must follow the faces"
                                 : " are not consecutive on the mesh boundary"));
    }
  }
  std::size_t boundary_vertices = 0;
  for (Vertex v : disk.vertices()) {
    if (disk.is_isolated(v)) {
      throw UsageError("embed_disk: vertex " + std::to_string(v.idx()) +
                       " is isolated; the disk must have none");
    }
    if (disk.is_boundary(v)) ++boundary_vertices;
  }
  if (boundary_vertices != n) {
    throw UsageError("embed_disk: the mesh has " + std::to_string(boundary_vertices) +
                     " boundary vertices but the loop lists " + std::to_string(n) +
                     "; a disk has exactly one boundary loop");
  }
  // Connected (every vertex reached from the boundary) and χ = V − E + F = 1: a disk. A second,
  // closed component would make the system singular; a handle would void Tutte's theorem.
  std::vector<char> seen(nv, 0);
  std::vector<Vertex> stack(boundary.begin(), boundary.end());
  for (Vertex v : boundary) seen[v.idx()] = 1;
  std::size_t reached = n;
  while (!stack.empty()) {
    const Vertex v = stack.back();
    stack.pop_back();
    disk.for_each_outgoing(v, [&](Halfedge h) {
      const Vertex w = disk.to_vertex(h);
      if (!seen[w.idx()]) {
        seen[w.idx()] = 1;
        ++reached;
        stack.push_back(w);
      }
    });
  }
  if (reached != nv) throw UsageError("embed_disk: the mesh is not connected");
  const long chi = static_cast<long>(nv) - static_cast<long>(disk.num_edges()) +
                   static_cast<long>(disk.num_faces());
  if (chi != 1) {
    throw UsageError("embed_disk: the mesh has Euler characteristic " + std::to_string(chi) +
                     ", not 1: it is not a topological disk");
  }
  return slot;
}

// Convex, counter-clockwise, simple: every turn is a left turn or straight (within tolerance)
// and the turns add up to one full revolution.
void check_convex(std::span<const Eigen::Vector2d> b, double tolerance) {
  const std::size_t n = b.size();
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e0 = b[i] - b[(i + n - 1) % n];
    const Eigen::Vector2d e1 = b[(i + 1) % n] - b[i];
    const double c = mesh::cross2(e0, e1);
    if (c < -tolerance * e0.norm() * e1.norm()) {
      throw UsageError("embed_disk: boundary_uv is not convex counter-clockwise at boundary[" +
                       std::to_string(i) + "] (a right turn)");
    }
    turning += std::atan2(c, e0.dot(e1));
  }
  if (std::abs(turning - kTwoPi) > 1e-6) {
    throw UsageError("embed_disk: boundary_uv turns " + std::to_string(turning / kTwoPi) +
                     " times around; a convex counter-clockwise polygon turns once");
  }
}

// The one-ring of an interior vertex v in counter-clockwise order, with edge vectors.
struct Ring {
  std::vector<Vertex> vertex;
  std::vector<Eigen::Vector3d> edge;  // p_j − p
  std::vector<double> weight;
  // Scratch space reused from vertex to vertex (no allocation per vertex).
  std::vector<double> angle;
  std::vector<double> polar;
  std::vector<Eigen::Vector2d> planar;
};

void gather_ring(const Mesh& disk, Vertex v, Ring& ring) {
  ring.vertex.clear();
  ring.edge.clear();
  const Eigen::Vector3d& p = disk.position(v);
  disk.for_each_outgoing(v, [&](Halfedge h) {
    const Vertex w = disk.to_vertex(h);
    ring.vertex.push_back(w);
    ring.edge.push_back(disk.position(w) - p);
  });
  ring.weight.assign(ring.vertex.size(), 0.0);
}

bool valid_weights(const std::vector<double>& w) {
  double sum = 0.0;
  for (double x : w) {
    if (!std::isfinite(x) || x < 0.0) return false;
    sum += x;
  }
  return sum > 0.0 && std::isfinite(sum);
}

// Floater 2003, eq. (3.1): w_j = (tan(α_{j−1}/2) + tan(α_j/2)) / r_j, with α_j the angle at v
// between p_j and p_{j+1}. tan(α/2) = |a×b| / (|a||b| + a·b) stays accurate for small α.
bool mean_value_weights(Ring& ring) {
  const std::size_t d = ring.vertex.size();
  std::vector<double>& half_tan = ring.angle;
  half_tan.resize(d);
  for (std::size_t j = 0; j < d; ++j) {
    const Eigen::Vector3d& a = ring.edge[j];
    const Eigen::Vector3d& b = ring.edge[(j + 1) % d];
    const double denom = a.norm() * b.norm() + a.dot(b);
    if (!(denom > 0.0)) return false;  // α = π or a zero-length edge
    half_tan[j] = a.cross(b).norm() / denom;
  }
  for (std::size_t j = 0; j < d; ++j) {
    ring.weight[j] = (half_tan[(j + d - 1) % d] + half_tan[j]) / ring.edge[j].norm();
  }
  return valid_weights(ring.weight);
}

// Floater 1997, §5–6: map the star to the plane by the discrete geodesic polar map (|q_j| =
// |p_j − p|, angles scaled by 2π/Θ so they sum to 2π); for each neighbour l, the ray from q_l
// through the origin leaves the star through a sector (q_r, q_{r+1}), and the origin's
// barycentric coordinates in triangle (q_l, q_r, q_{r+1}) are non-negative; the weights are the
// average of these d coordinate vectors. On a planar star the map is a rigid motion, so each
// triangle reproduces p exactly: linear precision.
bool shape_preserving_weights(Ring& ring) {
  const std::size_t d = ring.vertex.size();
  if (d < 3) return false;
  std::vector<double>& theta = ring.angle;
  theta.resize(d);
  double total = 0.0;
  for (std::size_t j = 0; j < d; ++j) {
    if (!(ring.edge[j].squaredNorm() > 0.0)) return false;
    theta[j] = mesh::angle_between(ring.edge[j], ring.edge[(j + 1) % d]);
    total += theta[j];
  }
  if (!(total > 0.0)) return false;
  const double scale = kTwoPi / total;
  std::vector<double>& phi = ring.polar;
  std::vector<Eigen::Vector2d>& q = ring.planar;
  phi.resize(d);
  q.resize(d);
  double acc = 0.0;
  for (std::size_t j = 0; j < d; ++j) {
    // A sector of π or more leaves the origin outside the hull of the q_j: no convex
    // combination exists (a sharp cone tip); the caller falls back.
    if (theta[j] * scale >= std::numbers::pi) return false;
    phi[j] = acc;
    const double r = ring.edge[j].norm();
    q[j] = Eigen::Vector2d(r * std::cos(acc), r * std::sin(acc));
    acc += theta[j] * scale;
  }
  std::fill(ring.weight.begin(), ring.weight.end(), 0.0);
  // Whether the neighbour k steps counter-clockwise from q_l is at least π from it: monotone in
  // k for each l.
  const auto past_half = [&](std::size_t l, std::size_t k) {
    const std::size_t j = (l + k) % d;
    const double delta = j > l ? phi[j] - phi[l] : phi[j] + kTwoPi - phi[l];
    return delta >= std::numbers::pi;
  };
  // The first neighbour at least π counter-clockwise from q_l ends the crossed sector (k = d − 1
  // when none up to d − 2 is). It moves forward with l, so the search starts where the last one
  // ended (less one step): linear in the valence instead of quadratic.
  std::size_t k = 1;
  for (std::size_t l = 0; l < d; ++l) {
    k = std::clamp<std::size_t>(k, 2, d - 1) - 1;
    while (k > 1 && past_half(l, k - 1)) --k;
    while (k + 1 < d && !past_half(l, k)) ++k;
    const std::size_t r1 = (l + k) % d;
    const std::size_t r0 = (l + k - 1) % d;
    const Eigen::Vector2d& a = q[l];
    const Eigen::Vector2d& b = q[r0];
    const Eigen::Vector2d& c = q[r1];
    // Barycentric coordinates of the origin: sub-triangle areas over the triangle's area.
    double mu[3] = {mesh::cross2(b, c), mesh::cross2(c, a), mesh::cross2(a, b)};
    // Rounding can leave a coordinate slightly negative when the origin is on an edge.
    for (double& m : mu) m = std::max(m, 0.0);
    const double sum = mu[0] + mu[1] + mu[2];
    if (!(sum > 0.0)) return false;
    ring.weight[l] += mu[0] / sum;
    ring.weight[r0] += mu[1] / sum;
    ring.weight[r1] += mu[2] / sum;
  }
  return valid_weights(ring.weight);
}

void uniform_weights(Ring& ring) { std::fill(ring.weight.begin(), ring.weight.end(), 1.0); }

// Fills ring.weight for v, before any divisor and normalization. Returns false when it had to
// fall back.
bool compute_weights(const Mesh& disk, Vertex v, EmbeddingWeights kind, Ring& ring) {
  gather_ring(disk, v, ring);
  bool ok = true;
  switch (kind) {
    case EmbeddingWeights::kShapePreserving:
      ok = shape_preserving_weights(ring);
      if (!ok && !mean_value_weights(ring)) uniform_weights(ring);
      break;
    case EmbeddingWeights::kMeanValue:
      ok = mean_value_weights(ring);
      if (!ok) uniform_weights(ring);
      break;
    case EmbeddingWeights::kUniform:
      uniform_weights(ring);
      break;
  }
  return ok;
}

template <class Solver>
Eigen::MatrixX2d solve_with(Solver& solver, const Eigen::SparseMatrix<double>& a,
                            const Eigen::MatrixX2d& rhs, const char* name) {
  solver.compute(a);
  if (solver.info() != Eigen::Success) {
    throw MethodError(std::string("embed_disk: ") + name + " factorization failed");
  }
  Eigen::MatrixX2d x = solver.solve(rhs);
  if (solver.info() != Eigen::Success) {
    throw MethodError(std::string("embed_disk: ") + name + " solve failed");
  }
  return x;
}

}  // namespace

namespace detail {

EmbeddingSystem::EmbeddingSystem(const Mesh& disk, std::span<const Vertex> boundary,
                                 std::span<const Eigen::Vector2d> boundary_uv,
                                 const EmbeddingOptions& options)
    : disk_(disk),
      weights_(options.weights),
      degenerate_area_ratio_(options.degenerate_area_ratio),
      max_relative_residual_(options.max_relative_residual) {
  const mesh::Stopwatch start;
  if (boundary.size() != boundary_uv.size()) {
    throw UsageError("embed_disk: " + std::to_string(boundary.size()) + " boundary vertices but " +
                     std::to_string(boundary_uv.size()) + " boundary positions");
  }
  if (boundary.size() < 3) throw UsageError("embed_disk: the boundary needs at least 3 vertices");
  if (disk.empty()) throw UsageError("embed_disk: the mesh has no faces");
  const std::size_t nv = disk.num_vertices();
  const std::vector<Index> slot = check_boundary(disk, boundary);
  for (std::size_t i = 0; i < boundary_uv.size(); ++i) {
    if (!boundary_uv[i].allFinite()) {
      throw UsageError("embed_disk: boundary_uv[" + std::to_string(i) + "] is not finite");
    }
    if (boundary_uv[i] == boundary_uv[(i + 1) % boundary_uv.size()]) {
      throw UsageError("embed_disk: boundary_uv[" + std::to_string(i) +
                       "] equals the next position");
    }
  }
  if (options.require_convex_boundary) check_convex(boundary_uv, options.convexity_tolerance);

  boundary_uv_.assign(nv, Eigen::Vector2d::Zero());
  Eigen::Vector2d lo = boundary_uv[0], hi = boundary_uv[0];
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    boundary_uv_[boundary[i].idx()] = boundary_uv[i];
    polygon_area_ += 0.5 * mesh::cross2(boundary_uv[i], boundary_uv[(i + 1) % boundary.size()]);
    lo = lo.cwiseMin(boundary_uv[i]);
    hi = hi.cwiseMax(boundary_uv[i]);
  }
  extent_ = (hi - lo).norm();

  // Unknown k is the k-th interior vertex in index order (deterministic numbering).
  unknown_.assign(nv, kInvalidIndex);
  for (Vertex v : disk.vertices()) {
    if (slot[v.idx()] == kInvalidIndex) {
      unknown_[v.idx()] = static_cast<Index>(interior_.size());
      interior_.push_back(v);
    }
  }
  // The weights from the 3D one-rings, before divisors and normalization: the same for every
  // solve, so computed once.
  offset_.assign(interior_.size() + 1, 0);
  nbr_.reserve(6 * interior_.size());
  weight_.reserve(6 * interior_.size());
  Ring ring;
  for (std::size_t k = 0; k < interior_.size(); ++k) {
    if (!compute_weights(disk, interior_[k], options.weights, ring)) ++fallback_vertices_;
    for (std::size_t j = 0; j < ring.vertex.size(); ++j) {
      nbr_.push_back(ring.vertex[j].idx());
      weight_.push_back(ring.weight[j]);
    }
    offset_[k + 1] = nbr_.size();
  }
  setup_seconds_ = start.seconds();
}

EmbeddingResult EmbeddingSystem::solve(std::span<const double> divisor) {
  const mesh::Stopwatch start;
  const std::size_t nv = disk_.num_vertices();
  if (!divisor.empty()) {
    if (divisor.size() != nv) {
      throw UsageError("embed_disk: neighbor_divisor has " + std::to_string(divisor.size()) +
                       " values for " + std::to_string(nv) + " vertices");
    }
    for (std::size_t i = 0; i < nv; ++i) {
      if (!(divisor[i] > 0.0) || !std::isfinite(divisor[i])) {
        throw UsageError("embed_disk: neighbor_divisor[" + std::to_string(i) +
                         "] is not positive and finite");
      }
    }
  }

  EmbeddingResult result;
  result.uv = boundary_uv_;
  const std::size_t m = interior_.size();
  result.interior_vertices = m;
  result.fallback_vertices = fallback_vertices_;

  if (m > 0) {
    // Row k: u_k − Σ_{j interior} λ_kj u_j = Σ_{j boundary} λ_kj uv_j, with λ the weights
    // divided by the neighbours' divisors and normalized to sum 1.
    const bool symmetric = weights_ == EmbeddingWeights::kUniform && divisor.empty();
    std::vector<double> lambda(weight_.size());
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(m + nbr_.size());
    Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(m), 2);
    for (std::size_t k = 0; k < m; ++k) {
      double sum = 0.0;
      for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e) {
        lambda[e] = divisor.empty() ? weight_[e] : weight_[e] / divisor[nbr_[e]];
        sum += lambda[e];
      }
      for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e) lambda[e] /= sum;
      // The uniform system is multiplied by the valence so that it is the symmetric graph
      // Laplacian (row scaling does not change the solution).
      const double row_scale = symmetric ? static_cast<double>(offset_[k + 1] - offset_[k]) : 1.0;
      const auto row = static_cast<Eigen::Index>(k);
      triplets.emplace_back(row, row, row_scale);
      for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e) {
        const double entry = lambda[e] * row_scale;
        const Index w = nbr_[e];
        if (unknown_[w] != kInvalidIndex) {
          triplets.emplace_back(row, static_cast<Eigen::Index>(unknown_[w]), -entry);
        } else {
          rhs.row(row) += entry * result.uv[w].transpose();
        }
      }
    }
    const auto size = static_cast<Eigen::Index>(m);
    Eigen::SparseMatrix<double> a(size, size);
    const auto assemble = [&](Eigen::SparseMatrix<double>& s) {
      s.setFromTriplets(triplets.begin(), triplets.end());
      s.makeCompressed();
      result.nonzeros = static_cast<std::size_t>(s.nonZeros());
    };
    if (symmetric || order_.size() == 0) assemble(a);

    Eigen::MatrixX2d x;
    if (symmetric) {
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
      x = solve_with(solver, a, rhs, "SimplicialLDLT");
      result.cholesky = true;
    } else {
      // The pattern is symmetric (the mesh's adjacency) and I − Λ is a row diagonally dominant
      // M-matrix, so elimination in diagonal order is stable (growth factor ≤ 2, Higham,
      // "Accuracy and Stability of Numerical Algorithms", Thm. 9.9). So we order for fill with
      // AMD on the symmetric pattern ourselves and let SparseLU keep that order, taking the
      // diagonal pivot unless it is 100× smaller than the column's largest entry: ~2.5× faster
      // than its default COLAMD with partial pivoting on 100K vertices. The residual check
      // below still guards the result. The pattern is the same for every solve: one ordering.
      if (order_.size() == 0) {
        Eigen::AMDOrdering<int>()(a, order_);
        position_.resize(m);
        for (std::size_t i = 0; i < m; ++i) position_[order_.indices()[i]] = static_cast<int>(i);
      }
      // B = Pᵀ A P has B(i, j) = A(p(i), p(j)), so the triplets go straight to their places
      // (the sparse product Pᵀ A P took 3% of dragon's instructions).
      for (Eigen::Triplet<double>& t : triplets)
        t = Eigen::Triplet<double>(position_[t.row()], position_[t.col()], t.value());
      Eigen::SparseMatrix<double> b(size, size);
      assemble(b);
      Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::NaturalOrdering<int>> solver;
      solver.isSymmetric(true);
      solver.setPivotThreshold(0.01);
      const Eigen::MatrixX2d y = solve_with(solver, b, order_.transpose() * rhs, "SparseLU");
      x = order_ * y;
    }
    for (std::size_t k = 0; k < m; ++k) {
      result.uv[interior_[k].idx()] = x.row(static_cast<Eigen::Index>(k)).transpose();
    }

    double worst = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      Eigen::Vector2d combo = Eigen::Vector2d::Zero();
      for (std::size_t e = offset_[k]; e < offset_[k + 1]; ++e)
        combo += lambda[e] * result.uv[nbr_[e]];
      const double r = (result.uv[interior_[k].idx()] - combo).lpNorm<Eigen::Infinity>();
      worst = std::isfinite(r) ? std::max(worst, r) : std::numeric_limits<double>::infinity();
    }
    result.residual = worst / extent_;
    if (max_relative_residual_ > 0.0 && !(result.residual <= max_relative_residual_)) {
      throw MethodError("embed_disk: the linear solve is inaccurate (relative residual " +
                        std::to_string(result.residual) + ")");
    }
  }

  const double min_area = degenerate_area_ratio_ * std::abs(polygon_area_);
  for (Face f : disk_.faces()) {
    const auto v = disk_.vertices(f);
    const Eigen::Vector2d& a = result.uv[v[0].idx()];
    const double area = 0.5 * mesh::cross2(result.uv[v[1].idx()] - a, result.uv[v[2].idx()] - a);
    if (area <= min_area) {
      result.degenerate.push_back(f);
      if (area < -min_area) ++result.flipped;
    }
  }
  result.seconds = setup_seconds_ + start.seconds();
  setup_seconds_ = 0.0;
  return result;
}

}  // namespace detail

EmbeddingResult embed_disk(const Mesh& disk, std::span<const Vertex> boundary,
                           std::span<const Eigen::Vector2d> boundary_uv,
                           const EmbeddingOptions& options) {
  detail::EmbeddingSystem system(disk, boundary, boundary_uv, options);
  return system.solve(options.neighbor_divisor);
}

}  // namespace rectatlas::param
