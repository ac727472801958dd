#pragma once
// The fluid solver's state and per-cell geometry (include/rectatlas/pde/fluid.h), shared by the
// step (fluid.cpp), the cell–sample transfers (fluid_cells.cpp) and the back-traces
// (fluid_trace.cpp).

#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/fluid.h>

#include <algorithm>

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <vector>

namespace rectatlas::pde {

struct FluidSolver::State {
  const ChartGrids* grids = nullptr;
  FluidOptions options;
  double time = 0.0;
  int steps = 0;
  //! Counts the changes of d; back_trace() reconstructs u and v when it has moved on.
  std::uint64_t changes = 1, traced = 0;

  // Cells, chart by chart, row by row: chart k's cell (i, j) is cell_first[k] + j·w + i.
  std::vector<std::size_t> cell_first;
  //! What the back-traces read of a chart, in one place: its size, the slot of its sample
  //! (0, 0), its row stride and its first cell.
  struct ChartInfo {
    double w = 0.0, h = 0.0;
    std::int64_t wi = 0, hi = 0;
    std::size_t core = 0, stride = 0, cells = 0;
  };
  std::vector<ChartInfo> info;
  //! Q, the cell's stiffness block over corners 10, 01, 11: (q₁₁, q₁₂, q₁₃, q₂₂, q₂₃, q₃₃).
  std::vector<std::array<double, 6>> q;
  std::vector<double> area;  //!< Σ of the cell's lumped mass; 0 for a degenerate cell
  //! The cell's mean Jacobian columns x_u, x_v, and its unit normal.
  std::vector<std::array<float, 6>> jacobian;
  std::vector<std::array<float, 3>> normal;
  std::vector<Eigen::Vector3d> centre;  //!< the mean of its corners
  //! The velocity: line integrals along the edges 00→10, 00→01, 00→11.
  std::vector<Eigen::Vector3d> d;

  // Sample fields (slots of grids->layout).
  ChartField<Eigen::Vector3d> u;          //!< reconstructed velocity, copies equal
  ChartField<Eigen::Vector3d> u_carried;  //!< u after viscosity: what advection carries
  //! u in texel components of each slot's chart: what the back-traces follow.
  ChartField<Eigen::Vector2f> v;
  std::array<ChartField<double>, kMaxDyes> dye, dye_next;
  // Scratch of the cell → sample transfers.
  mutable std::vector<Eigen::Vector3d> cell_scratch;
  mutable ChartField<Eigen::Matrix<double, 6, 1>> slot_scratch;
  mutable ChartField<double> scalar_scratch;
  //! Rows of core slots (chart, j) and of cells, the units of the parallel loops.
  std::vector<std::array<std::int64_t, 2>> slot_rows, cell_rows;

  std::vector<double> pressure, previous_pressure, rhs;
  //! One 3-D component of u and its right-hand side in the viscous solve.
  std::vector<double> component, component_rhs;
  std::unique_ptr<PoissonSolver> poisson, viscous;

  // Jets: the cells and owner slots each one touches, with their Gaussian weights.
  struct Touch {
    std::size_t index = 0;
    double weight = 0.0;
  };
  //! A jet's push on one cell: d += dt · strength · delta.
  struct Push {
    std::size_t cell = 0;
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
  };
  std::vector<std::vector<Push>> jet_cells;
  std::vector<std::vector<Touch>> jet_samples;

  TraceCounts counts;
  Seconds seconds;

  std::size_t cell(Index k, std::int64_t i, std::int64_t j) const {
    return cell_first[k] + static_cast<std::size_t>(j * grids->layout->width[k] + i);
  }
};

namespace fluid {

// Local trace counters, added to the shared ones once per chunk.
struct Counters {
  std::size_t side = 0, corner = 0, vertex = 0, boundary = 0;
};

// Cell c's texel components E^T Q d times its area, from Q d (s.cell_scratch after the cell
// products), and the same as a 3-D vector through the cell's mean Jacobian.
inline Eigen::Vector2d area_texel_velocity(const FluidSolver::State& s, std::size_t c) {
  const Eigen::Vector3d& qd = s.cell_scratch[c];
  return {qd[0] + qd[2], qd[1] + qd[2]};
}
inline Eigen::Vector3d area_velocity(const FluidSolver::State& s, std::size_t c) {
  const Eigen::Vector2d t = area_texel_velocity(s, c);
  const auto& j = s.jacobian[c];
  return {j[0] * t[0] + j[3] * t[1], j[1] * t[0] + j[4] * t[1], j[2] * t[0] + j[5] * t[1]};
}

// The cells' geometry and the trace's corner rules, once.
void set_up_cells(FluidSolver::State& s);
using Vector6d = Eigen::Matrix<double, 6, 1>;
// The velocity at the samples from the cells' d (copies equal; halo untouched), and when
// `texel` is given the trace velocity there in each chart's texel frame.
void reconstruct(const FluidSolver::State& s, ChartField<Eigen::Vector3d>& out,
                 ChartField<Eigen::Vector2f>* texel = nullptr);
// B d per surface sample (the weak divergence, K's sign: B D = K) into s.rhs.
void weak_divergence(const FluidSolver::State& s, std::vector<double>& out);
// d −= D p.
void subtract_gradient(FluidSolver::State& s, const std::vector<double>& p);
// Σ_i fn(i) over [0, n) in fixed blocks summed in order: the same bits on any thread count.
template <class Fn>
double sum(std::size_t n, Fn&& fn) {
  constexpr std::size_t kBlock = 8192;
  std::vector<double> part((n + kBlock - 1) / kBlock, 0.0);
  mesh::parallel_for(part.size(), 1, [&](std::size_t b) {
    double acc = 0.0;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) acc += fn(i);
    part[b] = acc;
  });
  double total = 0.0;
  for (double x : part) total += x;
  return total;
}

// √(Σ b² / M) over the samples with mass.
double divergence_norm(const SurfaceOperators& ops, const std::vector<double>& b);

}  // namespace fluid
}  // namespace rectatlas::pde
