#pragma once
//! \file smoothing.h
//! \brief Feature-preserving bilateral smoothing of the geometry image on the chart grids
//! (Carr et al. 2006, §7 "Smoothing"; the filter of Fleishman, Drori and Cohen-Or 2003, with
//! the normals it moves along filtered first, bilaterally, as in Jones, Durand and Desbrun 2003
//! and Zheng et al. 2011).
//!
//! One iteration, every sample p of normal n (docs/pde.md, "Smoothing"):
//!   1. n from the grid: central differences across the halo (one-sided at the mesh boundary);
//!   2. normal_iterations times: n ← normalize(Σ_q W_c(|p − q|) W_n(|n − n_q|) n_q);
//!   3. p ← p + d n, q over the window of p, t = |q − p|, W_x(d) = exp(−d² / 2σ_x²):
//!      kFleishman:     d = Σ_q W_c(t) W_s(h) h / Σ_q W_c(t) W_s(h),  h = n · (q − p);
//!      kMidNormal:  d = Σ_q w h / Σ_q w,  h = ½ (n + n_q) · (q − p),
//!                   w = W_c(t) W_s(h) W_n(|n − n_q|): the height over the chord's mid-normal
//!                   is 0 between two points of a sphere or a plane (no shrinking), and between
//!                   a point of a crease and a neighbour on a face whose normal it has.
//! The window is the (2r + 1)² samples around p (r = kernel_radius; the halo holds the
//! neighbouring charts'). Then sync() and exchange(): the copies of a shared sample stay
//! bit-identical. At an interior extraordinary sample (valence ≠ 4) the window is the paper's
//! n-gon, its n side and n diagonal neighbours, and its normal the sum of its n cells' normals.
//! Samples on the mesh boundary stay where they are. The arithmetic is float; exp() is a
//! polynomial of 2^f with relative error below 4·10⁻⁶ (a weight, not a position).

#include <rectatlas/pde/chart_grids.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace rectatlas::pde {

enum class SmoothingMethod : std::uint8_t {
  kMidNormal,  //!< heights over the chords' mid-normals: no shrinking, creases kept
  kFleishman,  //!< Fleishman et al. 2003: the neighbours' heights over p's tangent plane
};

struct SmoothingOptions {
  SmoothingMethod method = SmoothingMethod::kMidNormal;
  //! Iterations; 0: 10.
  int iterations = 0;
  //! σ_c in surface units; 0: kernel_radius / 2 mean sample spacings (the window reaches 2σ_c,
  //! as Fleishman et al.'s neighbourhood).
  double sigma_spatial = 0.0;
  //! σ_s in surface units (offsets along the normal much larger than this are features, kept);
  //! 0: one mean sample spacing.
  double sigma_range = 0.0;
  //! σ_n of the normal filter, on |n − n_q| (2 sin(θ/2) for normals θ apart); 0: 0.2 (about 11.5°).
  double sigma_normal = 0.0;
  //! Passes of the normal filter per iteration; 0 moves along the grid normals (Fleishman's
  //! filter as published).
  int normal_iterations = 4;
  //! r: the window is (2r + 1)² samples, 1 … the grids' halo (2: 5 × 5).
  int kernel_radius = 2;
  //! Called after each iteration with (iterations done, iterations): false stops there.
  std::function<bool(int, int)> progress;
};

struct SmoothingResult {
  //! The smoothed surface positions, exchanged (NaN beyond the mesh boundary, as grids.positions).
  ChartField<Eigen::Vector3d> positions;
  //! Per iteration: the mean and largest step |d| of a surface sample in it (surface units).
  struct Iteration {
    double mean_move = 0.0, max_move = 0.0;
  };
  std::vector<Iteration> per_iteration;
  int iterations = 0;    //!< iterations done
  bool stopped = false;  //!< progress() returned false
  //! Widths used, surface units, and the mean sample spacing √(area / samples) they came from.
  double sigma_spatial = 0.0, sigma_range = 0.0, sigma_normal = 0.0, spacing = 0.0;
  //! From the input positions to the result, over the surface samples (surface units).
  double mean_move = 0.0, max_move = 0.0;
  double seconds_setup = 0.0, seconds_iterations = 0.0;
};

//! Smooths grids.positions in the caller's task arena; bit-identical on any thread count.
//! \throws UsageError for a kernel radius outside 1 … the grids' halo, a negative or non-finite
//! width, negative iterations.
SmoothingResult smooth_positions(const ChartGrids& grids, const SmoothingOptions& options = {});

}  // namespace rectatlas::pde
