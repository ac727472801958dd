#pragma once
//! \file fluid.h
//! \brief Stable fluids on the chart grids (Carr et al. 2006, §7 "Real-Time Fluid Flow on
//! Surfaces"; Stam 1999): incompressible Navier–Stokes on the surface with semi-Lagrangian
//! advection whose back-traces cross chart borders, implicit viscosity, and a pressure
//! projection solved over the whole atlas with the intrinsic operators, so the texel grids'
//! distortion is corrected (as Stam 2003 suggests) rather than ignored.
//!
//! Discretization (docs/pde.md, "Fluids"): the velocity is a covector per texel cell, its line
//! integrals d = (d₁₀, d₀₁, d₁₁) along the cell's edges from corner 00 to corners 10, 01 and 11
//! (three numbers: the two of a constant covector and the cell's twist). Its inner product is the
//! cell's block of the stiffness K that SurfaceOperators sums (cell_element), so the weak
//! divergence B d at the samples and the gradient D p of a pressure (its differences along the
//! same edges) satisfy B D = K exactly: the projection d ← d − D p with K p = B d leaves B d equal
//! to the Poisson solve's residual, and the projection can only lower the kinetic energy
//! ½ Σ dᵀ Q d. Dye is one
//! value per surface sample. A step: reconstruct the velocity at the samples (3-D, area-weighted
//! over the cells around them), advect the dye along it, diffuse it (viscosity, backward Euler),
//! advect it into the cells (its value at each cell centre's foot, carried to the cell's tangent
//! plane by the rotation between the normals), add the forces, project.
//!
//! Back-traces: second-order Runge–Kutta in texel coordinates. Each leg is a straight segment in
//! the texel frame, unfolded chart by chart: where it leaves a chart it goes on in the neighbour's
//! frame across the side run it meets (the run's frame change, as the halo exchange uses it), so
//! sides, T-junctions, corners, self-bordering charts and extraordinary vertices (any valence) need
//! no rule of their own: a segment past a corner crosses the sides it meets in the order it meets
//! them. A segment that meets the mesh boundary stops on it (no flow through it; the projection's
//! natural boundary condition makes the normal flux vanish).

#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/poisson.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

namespace rectatlas::pde {

inline constexpr int kMaxDyes = 3;

//! A force pushing the fluid near a point: acceleration `strength` · `direction` (projected onto
//! the surface) at the centre, falling off as a Gaussian of standard deviation radius / 2 (zero
//! beyond the radius), while start ≤ t < end. With dye ≥ 0 it is also a source of that dye.
struct Jet {
  Eigen::Vector3d position{0.0, 0.0, 0.0};   //!< mesh units
  Eigen::Vector3d direction{1.0, 0.0, 0.0};  //!< normalized on use
  double strength = 1.0;                     //!< acceleration, mesh units / s²
  double radius = 0.05;                      //!< mesh units
  double start = 0.0;                        //!< s
  double end = std::numeric_limits<double>::infinity();
  int dye = -1;           //!< the dye it releases, −1 none
  double dye_rate = 1.0;  //!< concentration per second at the centre (dye saturates at 1)
};

struct FluidOptions {
  double dt = 0.02;        //!< s per step
  double viscosity = 0.0;  //!< kinematic, mesh units² / s; 0: inviscid
  int dyes = 1;            //!< dye fields, 1 … kMaxDyes
  std::vector<Jet> jets;
  //! Root-mean-square speed of a seeded random, divergence-free initial velocity (mesh units / s);
  //! 0: the fluid starts at rest.
  double initial_speed = 0.0;
  std::uint64_t seed = 1;
  //! The projection's Poisson solve (tolerance: relative residual).
  PoissonOptions poisson{};
  //! Put back, after each advection, the dye the semi-Lagrangian step lost or gained, where the
  //! step changed it (docs/pde.md): ∫ dye changes only by the jets' sources. Off: the plain
  //! scheme (a smooth dye on the sphere at 64 texels drifts by 0.8% in 1000 steps).
  bool conserve_dye = true;
  //! The share of each cell's own velocity, less the interpolated one at its centre, that its
  //! advection carries along (0: plain semi-Lagrangian, whose bilinear lookup of the cells'
  //! averages at the samples smooths the flow every step, even at dt → 0; towards 1 the scheme
  //! keeps that detail, as FLIP does, and above about 0.85 it is no longer stable: a solid-body
  //! rotation on the sphere at 128 texels gains energy at 0.9). docs/pde.md has the figures.
  double keep_detail = 0.7;
  //! The viscous solve's relative residual.
  double viscosity_tolerance = 1e-6;
};

//! Back-trace counters of the last step, and of the back_trace() calls since (tests, the report).
struct TraceCounts {
  std::size_t traces = 0;
  std::size_t side_crossings = 0;    //!< across a side run into a neighbour (itself on a seam)
  std::size_t corner_crossings = 0;  //!< across a side run at a chart corner
  //! Ended after 32 chart-to-chart hops (a segment straight through a vertex, or a very long one).
  std::size_t stopped_at_vertex = 0;
  std::size_t stopped_at_boundary = 0;  //!< ended on the mesh boundary
};

//! Where a point is: a chart and real texel coordinates in its core (0 ≤ x ≤ w, 0 ≤ y ≤ h).
struct ChartPoint {
  Index chart = 0;
  Eigen::Vector2d at{0.0, 0.0};
};

struct FluidStepStats {
  double divergence_before = 0.0;  //!< area-weighted L2 norm of the divergence before projection
  //! … and after it: measured by project(); step() leaves it −1 (divergence() measures it, at
  //! the cost of a pass over the cells).
  double divergence_after = -1.0;
  PoissonStats poisson{};
  int viscosity_iterations = 0;
};

class FluidSolver {
 public:
  //! \pre grids built by make_chart_grids() of the chart set and atlas it is used with.
  //! \throws UsageError for invalid options (dt ≤ 0 or not finite, negative viscosity, dyes
  //! outside 1 … kMaxDyes, a negative initial speed, a jet whose radius is not positive, with a
  //! value that is not finite, or with a dye the options do not have).
  FluidSolver(const ChartGrids& grids, const FluidOptions& options);
  ~FluidSolver();
  FluidSolver(FluidSolver&&) noexcept;
  FluidSolver& operator=(FluidSolver&&) noexcept;

  //! One full step of dt. Runs in the caller's task arena; bit-identical on any thread count.
  FluidStepStats step();
  //! The projection alone (after set_velocity(), say).
  FluidStepStats project();

  //! Sets each cell's velocity to the tangential part of u(x, n) at its centre x (normal n).
  void set_velocity(
      const std::function<Eigen::Vector3d(const Eigen::Vector3d& x, const Eigen::Vector3d& n)>& u);
  //! Sets dye `d` at every sample from f(x).
  void set_dye(int d, const std::function<double(const Eigen::Vector3d& x)>& f);

  double time() const;
  int steps() const;
  //! ½ Σ_cells dᵀ Q d: ½ ∫ |u|² over the surface.
  double kinetic_energy() const;
  //! ∫ dye d over the surface (Σ M_p c_p).
  double total_dye(int d) const;
  //! Area-weighted L2 norm of the velocity's divergence now.
  double divergence() const;

  //! The velocity at every sample: 3-D (mesh units / s), copies equal, halo exchanged.
  ChartField<Eigen::Vector3d> velocity() const;
  //! Dye d at every sample, copies equal (the halo is not filled).
  const ChartField<double>& dye(int d) const;

  //! Where a point of chart k at texel coordinates p is after moving by the texel displacement
  //! `move` (in chart k's frame), following the back-trace rules; `turns` receives the quarter
  //! turns from chart k's frame to the arrival chart's.
  ChartPoint locate(Index k, const Eigen::Vector2d& p, const Eigen::Vector2d& move,
                    int* turns = nullptr) const;
  //! The surface position at a chart point (bilinear in its texel cell).
  Eigen::Vector3d position(const ChartPoint& p) const;
  //! The back-trace of the current velocity from a chart point over time dt.
  ChartPoint back_trace(const ChartPoint& from, double dt) const;

  const TraceCounts& trace_counts() const;
  struct Seconds {
    double reconstruct = 0.0, advect_dye = 0.0, viscosity = 0.0, advect_velocity = 0.0,
           forces = 0.0, projection = 0.0, setup = 0.0;
  };
  //! Summed over all steps so far.
  const Seconds& seconds() const;

  //! The solver's state (src/pde/fluid_state.h, internal).
  struct State;

 private:
  std::unique_ptr<State> s_;
};

}  // namespace rectatlas::pde
