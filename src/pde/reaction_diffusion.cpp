// Reaction–diffusion on the chart grids (include/rectatlas/pde/reaction_diffusion.h).

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/random.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/reaction_diffusion.h>
#include <rectatlas/pde/solver.h>

#include <fmt/format.h>
#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>
#include <vector>

namespace rectatlas::pde {
namespace {

// The reaction and the diffusion of one sample over one step, in float: (a, b) from the values,
// their Laplacians la, lb (surface units) and the sample's β (Turing only).
struct Coefficients {
  float dt = 0, da = 0, db = 0;  // da, db: D ℓ² in surface units
  float s = 0, feed = 0, kill = 0;
};

template <ReactionModel M>
inline void react(const Coefficients& c, float a, float b, float la, float lb, float beta,
                  float& a_out, float& b_out) {
  if constexpr (M == ReactionModel::kTuring) {
    a_out = a + c.dt * (c.s * (16.0f - a * b) + c.da * la);
    b_out = std::max(0.0f, b + c.dt * (c.s * (a * b - b - beta) + c.db * lb));
  } else {
    const float uvv = a * b * b;
    a_out = a + c.dt * (c.da * la - uvv + c.feed * (1.0f - a));
    b_out = b + c.dt * (c.db * lb + uvv - (c.feed + c.kill) * b);
  }
}

void check_finite_nonnegative(double x, const char* name) {
  if (!std::isfinite(x) || x < 0.0)
    throw UsageError(
        fmt::format("reaction-diffusion: {} is {}, not a finite number >= 0", name, x));
}

void check(const ReactionDiffusionOptions& o) {
  const TuringParameters& t = o.turing;
  const GrayScottParameters& g = o.gray_scott;
  for (const auto& [x, name] : {std::pair{t.s, "the Turing rate s"},
                                {t.da, "D_a"},
                                {t.db, "D_b"},
                                {t.beta, "beta"},
                                {t.beta_spread, "the beta spread"},
                                {g.du, "D_u"},
                                {g.dv, "D_v"},
                                {g.feed, "the feed F"},
                                {g.kill, "the kill k"},
                                {g.spot_density, "the spot density"},
                                {o.length, "the length"},
                                {o.dt, "dt"}})
    check_finite_nonnegative(x, name);
  if (o.steps < 0)
    throw UsageError(fmt::format("reaction-diffusion: steps is {}, not >= 0", o.steps));
}

// One row of explicit updates: both 9-point Laplacians and the reaction in one pass, the rows
// of the inputs (with their halo neighbours a stride away) and outputs given separately so that
// the loop vectorizes.
template <ReactionModel M>
void row_step(const Coefficients& c, const LaplaceStencil<float>& st, std::size_t row,
              std::ptrdiff_t n, std::ptrdiff_t stride, const float* __restrict a,
              const float* __restrict b, const float* __restrict beta, float* __restrict oa,
              float* __restrict ob) {
  const float* __restrict w0 = st.weights[0].data() + row;
  const float* __restrict w1 = st.weights[1].data() + row;
  const float* __restrict w2 = st.weights[2].data() + row;
  const float* __restrict w3 = st.weights[3].data() + row;
  const float* __restrict w4 = st.weights[4].data() + row;
  const float* __restrict w5 = st.weights[5].data() + row;
  const float* __restrict w6 = st.weights[6].data() + row;
  const float* __restrict w7 = st.weights[7].data() + row;
  const std::ptrdiff_t s = stride;
  for (std::ptrdiff_t x = 0; x < n; ++x) {
    const float va = a[x], vb = b[x];
    const float la = w0[x] * (a[x - 1 - s] - va) + w1[x] * (a[x - s] - va) +
                     w2[x] * (a[x + 1 - s] - va) + w3[x] * (a[x - 1] - va) +
                     w4[x] * (a[x + 1] - va) + w5[x] * (a[x - 1 + s] - va) +
                     w6[x] * (a[x + s] - va) + w7[x] * (a[x + 1 + s] - va);
    const float lb = w0[x] * (b[x - 1 - s] - vb) + w1[x] * (b[x - s] - vb) +
                     w2[x] * (b[x + 1 - s] - vb) + w3[x] * (b[x - 1] - vb) +
                     w4[x] * (b[x + 1] - vb) + w5[x] * (b[x - 1 + s] - vb) +
                     w6[x] * (b[x + s] - vb) + w7[x] * (b[x + 1 + s] - vb);
    react<M>(c, va, vb, la, lb, beta[x], oa[x], ob[x]);
  }
}

// One explicit step of every core slot from (a, b) into (a2, b2), then sync and exchange.
template <ReactionModel M>
void explicit_step(const ChartGrids& g, const std::vector<double>& mass,
                   const LaplaceStencil<float>& st, const Coefficients& c,
                   const ChartField<float>& beta, const ChartField<float>& a,
                   const ChartField<float>& b, ChartField<float>& a2, ChartField<float>& b2) {
  const GridLayout& l = *g.layout;
  const float* fa = a.values.data();
  const float* fb = b.values.data();
  const float* fbeta = beta.values.data();
  float* oa = a2.values.data();
  float* ob = b2.values.data();
  mesh::parallel_for(l.num_charts(), 1, [&](std::size_t chart) {
    const auto k = static_cast<Index>(chart);
    const auto stride = static_cast<std::ptrdiff_t>(l.stride[k]);
    const auto n = static_cast<std::ptrdiff_t>(l.width[k] + 1);
    for (std::int64_t j = 0; j <= l.height[k]; ++j) {
      const std::size_t row = l.index(k, 0, j);
      row_step<M>(c, st, row, n, stride, fa + row, fb + row, fbeta + row, oa + row, ob + row);
    }
  });
  // Samples whose K row is not a 3 × 3 window (stars of valence 5 or more): from K's rows.
  mesh::parallel_for(st.irregular_slot.size(), 64, [&](std::size_t i) {
    const SurfaceOperators& ops = g.operators;
    const std::size_t p = st.irregular_sample[i], slot = st.irregular_slot[i];
    const double m = mass[p];
    const std::size_t own = g.halo.owner_slot[p];
    double sa = 0.0, sb = 0.0;
    for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e) {
      const std::size_t q = g.halo.owner_slot[ops.column[e]];
      sa += ops.stiffness[e] * (static_cast<double>(fa[q]) - fa[own]);
      sb += ops.stiffness[e] * (static_cast<double>(fb[q]) - fb[own]);
    }
    const auto la = static_cast<float>(m > 0.0 ? -sa / m : 0.0);
    const auto lb = static_cast<float>(m > 0.0 ? -sb / m : 0.0);
    react<M>(c, fa[slot], fb[slot], la, lb, fbeta[slot], oa[slot], ob[slot]);
  });
  sync(g.halo, a2);
  sync(g.halo, b2);
  exchange(g.halo, a2);
  exchange(g.halo, b2);
}

// Selective mass scaling (operators.h, stable_mass()) at the run's step, and what it added. On
// the bunny at 512 texels the plain limit is 2e-4 of the models' step (cells the
// parametrization shears hard near a few corners); at the default step 10% of the samples get
// scaled there.
std::vector<double> scaled_mass(const SurfaceOperators& ops, double c, ReactionDiffusionResult& r) {
  std::vector<double> out = stable_mass(ops, c);
  double added = 0.0;
  for (std::size_t p = 0; p < ops.num_samples(); ++p)
    if (out[p] > ops.mass[p]) {
      added += out[p] - ops.mass[p];
      ++r.samples_scaled;
    }
  r.mass_added = ops.area > 0.0 ? added / ops.area : 0.0;
  return out;
}

// The q-quantile over the samples of their Gershgorin bounds (K_pp + Σ|K_pq|) / M_p.
double rate_quantile(const SurfaceOperators& ops, double q) {
  std::vector<double> rate;
  rate.reserve(ops.num_samples());
  for (std::size_t p = 0; p < ops.num_samples(); ++p) {
    if (ops.mass[p] > 0.0) rate.push_back(ops.row_bound(p) / ops.mass[p]);
  }
  if (rate.empty()) return 0.0;
  const auto at = static_cast<std::ptrdiff_t>(q * static_cast<double>(rate.size() - 1));
  std::nth_element(rate.begin(), rate.begin() + at, rate.end());
  return rate[static_cast<std::size_t>(at)];
}

// Backward Euler for the diffusion, forward for the reaction, over the sample ids. The systems
// M + dt·D·ℓ²·K are solved by conjugate gradients with a Jacobi preconditioner, warm-started
// from the last step: a direct factorization took 8 s per species for the bunny's 200K samples
// (Eigen's SimplicialLDLT), the iterations need no setup, and the diagonal scaling takes care
// of the few samples in sheared cells whose rows are far heavier than the rest.
class ImplicitStepper {
 public:
  ImplicitStepper(const ChartGrids& g, const Coefficients& c)
      : g_(g),
        c_(c),
        matrix_a_(implicit_matrix(g.operators, static_cast<double>(c.dt) * c.da)),
        matrix_b_(implicit_matrix(g.operators, static_cast<double>(c.dt) * c.db)) {
    for (auto* s : {&solve_a_, &solve_b_}) {
      s->setTolerance(kTolerance);
      s->setMaxIterations(1000);
    }
    solve_a_.compute(matrix_a_);
    solve_b_.compute(matrix_b_);
  }

  template <ReactionModel M>
  void step(const ChartField<float>& beta, ChartField<float>& a, ChartField<float>& b) {
    const SurfaceOperators& ops = g_.operators;
    const auto n = static_cast<Eigen::Index>(ops.num_samples());
    Eigen::VectorXd ra(n), rb(n), xa(n), xb(n);
    for (Eigen::Index p = 0; p < n; ++p) {
      const std::size_t own = g_.halo.owner_slot[static_cast<std::size_t>(p)];
      float a2 = 0.0f, b2 = 0.0f;
      // The reaction alone: the Laplacians are taken implicitly below.
      react<M>(c_, a.values[own], b.values[own], 0.0f, 0.0f, beta.values[own], a2, b2);
      const double m = implicit_mass(ops, static_cast<std::size_t>(p));
      ra[p] = m * a2;
      rb[p] = m * b2;
      xa[p] = a.values[own];
      xb[p] = b.values[own];
    }
    const Eigen::VectorXd na = solve_a_.solveWithGuess(ra, xa);
    const Eigen::VectorXd nb = solve_b_.solveWithGuess(rb, xb);
    iterations_ += static_cast<std::size_t>(solve_a_.iterations() + solve_b_.iterations());
    for_each_core(*g_.layout, [&](Index, std::int64_t, std::int64_t, std::size_t s) {
      const auto p = static_cast<Eigen::Index>(g_.halo.sample_of_slot[s]);
      a.values[s] = static_cast<float>(na[p]);
      b.values[s] = static_cast<float>(M == ReactionModel::kTuring ? std::max(nb[p], 0.0) : nb[p]);
    });
    exchange(g_.halo, a);
    exchange(g_.halo, b);
  }
  std::size_t iterations() const { return iterations_; }

 private:
  static constexpr double kTolerance = 1e-7;
  using Solver = Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                                          Eigen::DiagonalPreconditioner<double>>;
  const ChartGrids& g_;
  Coefficients c_;
  Eigen::SparseMatrix<double> matrix_a_, matrix_b_;
  Solver solve_a_, solve_b_;
  std::size_t iterations_ = 0;
};

// The starting fields: per surface sample, so that every copy agrees.
void initial_state(const ChartGrids& g, const ReactionDiffusionOptions& o, double length,
                   ChartField<float>& a, ChartField<float>& b, ChartField<float>& beta) {
  const std::size_t n = g.topology.num_samples();
  std::vector<float> va(n), vb(n), vbeta(n, 0.0f);
  if (o.model == ReactionModel::kTuring) {
    const TuringParameters& t = o.turing;
    for (std::size_t p = 0; p < n; ++p) {
      va[p] = vb[p] = 4.0f;
      vbeta[p] =
          static_cast<float>(t.beta + t.beta_spread * (2.0 * mesh::uniform(o.seed, p) - 1.0));
    }
  } else {
    // Spots of radius 3ℓ (3D distance) at seeded samples, a little noise everywhere.
    const double area = g.operators.area;
    const auto spots = static_cast<std::size_t>(
        std::max(1.0, std::round(area / (length * length) * o.gray_scott.spot_density)));
    std::vector<Eigen::Vector3d> centre(spots);
    const auto position = [&](std::size_t p) {
      const auto [k, at] = g.topology.chart_texel(g.topology.owner[p]);
      return g.positions.at(k, at[0], at[1]);
    };
    for (std::size_t s = 0; s < spots; ++s)
      centre[s] = position(std::min(
          n - 1, static_cast<std::size_t>(mesh::uniform(o.seed, n + s) * static_cast<double>(n))));
    // The centres bucketed in a grid of cells 3ℓ wide: a sample looks at its cell and the 26
    // around it (the 1.7 G distance tests of all samples against all spots took 2 s on the
    // bunny at 1024 texels).
    const double cell = 3.0 * length, r2 = cell * cell;
    const auto key = [&](const Eigen::Vector3d& x, int dx, int dy, int dz) {
      const auto c = [&](double v, int d) {
        return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) + d) &
               0x1FFFFF;
      };
      return (c(x.x(), dx) << 42) | (c(x.y(), dy) << 21) | c(x.z(), dz);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> buckets;
    for (std::size_t s = 0; s < spots; ++s) buckets[key(centre[s], 0, 0, 0)].push_back(s);
    mesh::parallel_for_chunks(std::size_t{0}, n, 4096, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t p = lo; p < hi; ++p) {
        const Eigen::Vector3d x = position(p);
        bool in = false;
        for (int dz = -1; dz <= 1 && !in; ++dz)
          for (int dy = -1; dy <= 1 && !in; ++dy)
            for (int dx = -1; dx <= 1 && !in; ++dx) {
              const auto it = buckets.find(key(x, dx, dy, dz));
              if (it == buckets.end()) continue;
              for (std::size_t c : it->second) in = in || (x - centre[c]).squaredNorm() < r2;
            }
        const double noise = 0.02 * (mesh::uniform(o.seed, p) - 0.5);
        va[p] = static_cast<float>((in ? 0.5 : 1.0) + noise);
        vb[p] = static_cast<float>((in ? 0.25 : 0.0) + noise);
      }
    });
  }
  a = ChartField<float>(g.layout);
  b = ChartField<float>(g.layout);
  beta = ChartField<float>(g.layout);
  for_each_core(*g.layout, [&](Index, std::int64_t, std::int64_t, std::size_t s) {
    const std::size_t p = g.halo.sample_of_slot[s];
    a.values[s] = va[p];
    b.values[s] = vb[p];
    beta.values[s] = vbeta[p];
  });
  exchange(g.halo, a);
  exchange(g.halo, b);
  exchange(g.halo, beta);
}

template <ReactionModel M>
void run(const ChartGrids& g, const ReactionDiffusionOptions& o, const Coefficients& c,
         ReactionDiffusionResult& r, const ChartField<float>& beta) {
  const mesh::Stopwatch setup;
  std::optional<ImplicitStepper> implicit;
  std::optional<LaplaceStencil<float>> stencil;
  std::vector<double> scaled;
  if (r.implicit) {
    implicit.emplace(g, c);
  } else {
    scaled = scaled_mass(g.operators, static_cast<double>(std::max(c.da, c.db)) * r.dt, r);
    stencil.emplace(laplace_stencil<float>(g.topology, g.halo, g.operators, scaled));
  }
  ChartField<float> a2 = r.a, b2 = r.b;
  r.seconds_setup += setup.seconds();
  const mesh::Stopwatch steps;
  const int total = o.steps > 0 ? o.steps : default_steps(o.model);
  for (int n = 0; n < total; ++n) {
    if (o.progress && n % 64 == 0 && !o.progress(n, total)) {
      r.stopped = true;
      break;
    }
    if (implicit) {
      implicit->step<M>(beta, r.a, r.b);
    } else {
      explicit_step<M>(g, scaled, *stencil, c, beta, r.a, r.b, a2, b2);
      std::swap(r.a, a2);
      std::swap(r.b, b2);
    }
    ++r.steps;
  }
  if (o.progress && !r.stopped) o.progress(r.steps, total);
  if (implicit) r.solver_iterations = implicit->iterations();
  r.seconds_steps = steps.seconds();
}

// The models' own time step on their unit grid (Turk 1991, Pearson 1993 both take 1).
constexpr double kModelDt = 1.0;

}  // namespace

int default_steps(ReactionModel) { return 4000; }

ReactionDiffusionResult reaction_diffusion(const ChartGrids& g, const ReactionDiffusionOptions& o) {
  check(o);
  const mesh::Stopwatch setup;
  ReactionDiffusionResult r;
  const SurfaceOperators& ops = g.operators;
  if (ops.num_samples() == 0 || !(ops.area > 0.0))
    throw UsageError("reaction-diffusion: the grids have no surface");
  r.length =
      o.length > 0.0 ? o.length : std::sqrt(ops.area / static_cast<double>(ops.num_samples()));
  const bool turing = o.model == ReactionModel::kTuring;
  const double da = turing ? o.turing.da : o.gray_scott.du;
  const double db = turing ? o.turing.db : o.gray_scott.dv;
  const double l2 = r.length * r.length;
  const double fastest = std::max(da, db) * l2 * ops.max_rate;
  r.stable_dt = fastest > 0.0 ? 2.0 / fastest : std::numeric_limits<double>::infinity();
  r.implicit = o.steps_kind == StepKind::kImplicit;
  // With mass scaling the default step is what all but the stiffest 10% of the samples allow.
  const double bulk_rate = o.mass_scaling ? rate_quantile(ops, 0.9) : ops.max_rate;
  const double bulk_dt = bulk_rate > 0.0 ? 2.0 / (std::max(da, db) * l2 * bulk_rate) : kModelDt;
  r.dt = o.dt > 0.0 ? o.dt : r.implicit ? kModelDt : std::min(kModelDt, 0.9 * bulk_dt);
  if (!r.implicit && !o.mass_scaling && r.dt > r.stable_dt)
    throw UsageError(fmt::format(
        "reaction-diffusion: dt {:.6g} is above the explicit stability limit {:.6g} of these "
        "grids (2 / (D l^2 max_rate)); take a smaller dt, or implicit steps",
        r.dt, r.stable_dt));
  Coefficients c;
  c.dt = static_cast<float>(r.dt);
  c.da = static_cast<float>(da * l2);
  c.db = static_cast<float>(db * l2);
  c.s = static_cast<float>(o.turing.s);
  c.feed = static_cast<float>(o.gray_scott.feed);
  c.kill = static_cast<float>(o.gray_scott.kill);
  ChartField<float> beta;
  initial_state(g, o, r.length, r.a, r.b, beta);
  r.seconds_setup = setup.seconds();
  if (turing)
    run<ReactionModel::kTuring>(g, o, c, r, beta);
  else
    run<ReactionModel::kGrayScott>(g, o, c, r, beta);
  return r;
}

}  // namespace rectatlas::pde
