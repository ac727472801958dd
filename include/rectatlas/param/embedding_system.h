#pragma once
// The convex-combination system of one disk (embedding.h), set up once and solved for several
// sets of neighbour divisors, as the Yoshizawa relaxation does: the input checks, the weights
// from the 3D one-rings and the fill-reducing ordering are the same for every solve.

#include <rectatlas/param/embedding.h>

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

namespace rectatlas::param::detail {

class EmbeddingSystem {
 public:
  //! Checks the inputs as embed_disk() does (options.neighbor_divisor is not read) and computes
  //! the weights. `disk` must outlive the system. \throws UsageError as embed_disk().
  EmbeddingSystem(const Mesh& disk, std::span<const Vertex> boundary,
                  std::span<const Eigen::Vector2d> boundary_uv, const EmbeddingOptions& options);

  //! embed_disk()'s result with these neighbour divisors (empty: none); the first solve's
  //! seconds include the set-up. \throws UsageError for a bad divisor, MethodError as
  //! embed_disk().
  EmbeddingResult solve(std::span<const double> divisor);

 private:
  const Mesh& disk_;
  EmbeddingWeights weights_;
  double degenerate_area_ratio_;
  double max_relative_residual_;
  std::vector<Eigen::Vector2d> boundary_uv_;  // per disk vertex; zero inside
  double polygon_area_ = 0.0;
  double extent_ = 0.0;  // the boundary's bounding-box diagonal
  std::vector<Vertex> interior_;
  std::vector<Index> unknown_;  // per disk vertex, its interior number or kInvalidIndex
  // Interior vertex k's neighbours nbr_[offset_[k] .. offset_[k + 1]) and their weights before
  // divisors and normalization.
  std::vector<std::size_t> offset_;
  std::vector<Index> nbr_;
  std::vector<double> weight_;
  std::size_t fallback_vertices_ = 0;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order_;  // empty until used
  std::vector<int> position_;  // the inverse of order_: interior unknown → its row in order_
  double setup_seconds_ = 0.0;
};

}  // namespace rectatlas::param::detail
