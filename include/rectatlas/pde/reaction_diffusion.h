#pragma once
//! \file reaction_diffusion.h
//! \brief Two-species reaction–diffusion on the surface (Carr et al. 2006, §7 "Texture
//! Synthesis"): Turing's spots as Turk (1991) used them for textures on surfaces, and Gray–Scott
//! (Pearson 1993), stepped on the chart grids with the intrinsic Laplace–Beltrami operator, so
//! the pattern has the same scale everywhere on the surface whatever the parametrization's
//! stretch, and no seam.
//!
//! Both models are written in their own unit of length ℓ on the surface (ReactionDiffusionOptions
//! ::length): with L the Laplace–Beltrami operator in surface units, a species with the model's
//! coefficient D diffuses as D·ℓ²·L. The patterns' features are a few ℓ across.
//!   Turing:     a_t = s(16 − a b) + D_a ℓ² L a,   b_t = s(a b − b − β) + D_b ℓ² L b,  b ≥ 0,
//!               β = 12 ± a seeded random spread per sample, a = b = 4 at the start.
//!   Gray–Scott: u_t = D_u ℓ² L u − u v² + F(1 − u),   v_t = D_v ℓ² L v + u v² − (F + k) v,
//!               u = 1, v = 0 at the start but in seeded random spots (u = ½, v = ¼).
//! Explicit steps (forward Euler) are stable for dt ≤ 2 / (max D · ℓ² · ops.max_rate); where a
//! few samples make that limit small, selective mass scaling lifts it (see mass_scaling). The
//! implicit option takes the diffusion backward (M + dt D ℓ² K) and the reaction forward.

#include <rectatlas/pde/chart_grids.h>

#include <cstdint>
#include <functional>

namespace rectatlas::pde {

enum class ReactionModel : std::uint8_t { kTuring, kGrayScott };

//! How the diffusion is stepped (docs/pde.md, "Time steps").
enum class StepKind : std::uint8_t { kExplicit, kImplicit };

struct TuringParameters {
  double s = 0.05;           //!< reaction rate (smaller: larger spots)
  double da = 0.25;          //!< D_a
  double db = 0.0625;        //!< D_b
  double beta = 12.0;        //!< β's mean
  double beta_spread = 0.1;  //!< β's seeded random spread: β ∈ [β − spread, β + spread]
};

struct GrayScottParameters {
  double du = 0.21;   //!< D_u (Pearson's 2e-5 on his 256² grid of side 2.5, in grid units)
  double dv = 0.105;  //!< D_v
  double feed = 0.037;
  double kill = 0.06;
  //! Seeded spots at the start, per ℓ² of surface: one per 1 / spot_density.
  double spot_density = 1.0 / 400.0;
};

struct ReactionDiffusionOptions {
  ReactionModel model = ReactionModel::kTuring;
  TuringParameters turing;
  GrayScottParameters gray_scott;
  //! ℓ in surface units; 0: the mean sample spacing √(area / samples), so that the pattern is
  //! at the texel scale as in the paper (Turing spots about 6 texels across, Gray–Scott stripes
  //! about 8). A pattern k times coarser needs about k² times the steps.
  double length = 0.0;
  //! Steps; 0: the model's default (4000 each: on the bunny both patterns have filled the
  //! surface by then).
  int steps = 0;
  //! Model time per step; 0: 1 for implicit steps; for explicit ones 0.9 × the limit that all
  //! but the stiffest 10% of the samples allow, at most 1 (mass scaling takes care of the rest),
  //! or 0.9 × stable_dt without mass scaling.
  double dt = 0.0;
  //! Implicit: backward Euler for the diffusion (conjugate gradients warm-started from the last
  //! step), forward for the reaction.
  StepKind steps_kind = StepKind::kExplicit;
  //! Explicit steps: the few samples whose own stability limit is below dt get the mass that
  //! makes dt stable (selective mass scaling: they respond more slowly, nothing else changes).
  //! false: an explicit dt above the limit is refused.
  bool mass_scaling = true;
  std::uint64_t seed = 1;
  //! Called every few steps with (steps done, steps): returning false stops the run there.
  std::function<bool(int, int)> progress;
};

struct ReactionDiffusionResult {
  //! The two species (Turing a and b, Gray–Scott u and v), exchanged.
  ChartField<float> a, b;
  int steps = 0;                      //!< steps taken
  bool stopped = false;               //!< progress() returned false
  double dt = 0.0;                    //!< model time per step
  double stable_dt = 0.0;             //!< the explicit limit
  bool implicit = false;              //!< the steps were implicit
  std::size_t solver_iterations = 0;  //!< conjugate-gradient iterations, both species, all steps
  std::size_t samples_scaled = 0;     //!< samples whose mass mass_scaling raised
  double mass_added = 0.0;            //!< the mass it added, as a fraction of the area
  double length = 0.0;                //!< ℓ used
  double seconds_setup = 0.0, seconds_steps = 0.0;
};

//! The model's default steps.
int default_steps(ReactionModel model);

//! Runs the model on the grids (halo ≥ 1) in the caller's task arena; bit-identical on any
//! thread count. \throws UsageError for a non-finite or negative parameter, and for an explicit
//! dt above stable_dt without mass scaling (the message says the limit).
ReactionDiffusionResult reaction_diffusion(const ChartGrids& grids,
                                           const ReactionDiffusionOptions& options = {});

}  // namespace rectatlas::pde
