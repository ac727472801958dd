// The 9-point Laplace–Beltrami stencil taken from the rows of K, and its application.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/operators.h>

namespace rectatlas::pde {
namespace {

constexpr std::array<std::array<int, 2>, 8> kNeighbours{
    {{-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}}};

// Per slot, the surface sample it holds once exchanged: its own in the core, its source's where
// the halo copies one sample, kNoSample where it takes a mean or a fixed value.
std::vector<std::size_t> sample_of_every_slot(const HaloPlan& plan) {
  std::vector<std::size_t> id = plan.sample_of_slot;
  for (std::size_t n = 0; n < plan.copy_dst.size(); ++n)
    id[plan.copy_dst[n]] = plan.sample_of_slot[plan.copy_src[n]];
  return id;
}

}  // namespace

template <class S>
LaplaceStencil<S> laplace_stencil(const TexelTopology& t, const HaloPlan& plan,
                                  const SurfaceOperators& ops, std::span<const double> mass) {
  const GridLayout& l = *plan.layout;
  if (ops.num_samples() != t.num_samples())
    throw UsageError("laplace stencil: the operators are not of this topology");
  if (!mass.empty() && mass.size() != ops.num_samples())
    throw UsageError("laplace stencil: the mass has not one value per sample");
  if (mass.empty()) mass = ops.mass;
  LaplaceStencil<S> st;
  st.layout = plan.layout;
  for (auto& w : st.weights) w.assign(l.size(), S(0));
  const std::vector<std::size_t> id = sample_of_every_slot(plan);
  std::vector<char> seen_irregular(t.num_samples(), 0);
  for (Index k = 0; k < t.num_charts(); ++k)
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      for (std::int64_t i = 0; i <= l.width[k]; ++i) {
        const std::size_t slot = l.index(k, i, j);
        const std::size_t p = id[slot];
        const double m = mass[p];
        bool regular = true;
        std::array<bool, 8> used{};
        for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1] && m > 0.0; ++e) {
          const std::size_t q = ops.column[e];
          if (q == p) continue;
          int found = -1;
          for (int d = 0; d < 8 && found < 0; ++d) {
            const std::size_t s = l.index(k, i + kNeighbours[d][0], j + kNeighbours[d][1]);
            if (!used[d] && id[s] == q) found = d;
          }
          if (found < 0) {
            regular = false;
            break;
          }
          used[found] = true;
          st.weights[found][slot] = static_cast<S>(-ops.stiffness[e] / m);
        }
        if (!regular) {
          for (auto& w : st.weights) w[slot] = S(0);
          st.irregular_slot.push_back(slot);
          st.irregular_sample.push_back(p);
          if (!seen_irregular[p]) ++st.irregular_samples;
          seen_irregular[p] = 1;
        }
      }
  return st;
}

template <class S>
void apply_laplacian(const LaplaceStencil<S>& st, const HaloPlan& plan, const SurfaceOperators& ops,
                     const ChartField<S>& in, ChartField<S>& out) {
  const GridLayout& l = *st.layout;
  const S* f = in.values.data();
  S* o = out.values.data();
  {
    mesh::parallel_for(l.num_charts(), 1, [&](std::size_t c) {
      const auto k = static_cast<Index>(c);
      const auto stride = static_cast<std::ptrdiff_t>(l.stride[k]);
      std::array<std::ptrdiff_t, 8> off{};
      for (int d = 0; d < 8; ++d) off[d] = kNeighbours[d][0] + kNeighbours[d][1] * stride;
      for (std::int64_t j = 0; j <= l.height[k]; ++j) {
        const std::size_t row = l.index(k, 0, j);
        const std::size_t n = static_cast<std::size_t>(l.width[k] + 1);
        const S* w0 = st.weights[0].data() + row;
        const S* w1 = st.weights[1].data() + row;
        const S* w2 = st.weights[2].data() + row;
        const S* w3 = st.weights[3].data() + row;
        const S* w4 = st.weights[4].data() + row;
        const S* w5 = st.weights[5].data() + row;
        const S* w6 = st.weights[6].data() + row;
        const S* w7 = st.weights[7].data() + row;
        const S* c0 = f + row;
        S* out_row = o + row;
        for (std::size_t x = 0; x < n; ++x) {
          const S v = c0[x];
          const auto a = static_cast<std::ptrdiff_t>(x);
          out_row[x] = w0[x] * (c0[a + off[0]] - v) + w1[x] * (c0[a + off[1]] - v) +
                       w2[x] * (c0[a + off[2]] - v) + w3[x] * (c0[a + off[3]] - v) +
                       w4[x] * (c0[a + off[4]] - v) + w5[x] * (c0[a + off[5]] - v) +
                       w6[x] * (c0[a + off[6]] - v) + w7[x] * (c0[a + off[7]] - v);
        }
      }
    });
    mesh::parallel_for(st.irregular_slot.size(), 64, [&](std::size_t n) {
      const std::size_t p = st.irregular_sample[n];
      const double m = ops.mass[p];
      double s = 0.0;
      const double v = static_cast<double>(f[plan.owner_slot[p]]);
      for (std::size_t e = ops.row_start[p]; e < ops.row_start[p + 1]; ++e)
        s += ops.stiffness[e] * (static_cast<double>(f[plan.owner_slot[ops.column[e]]]) - v);
      o[st.irregular_slot[n]] = m > 0.0 ? static_cast<S>(-s / m) : S(0);
    });
  }
  sync(plan, out);
}

template LaplaceStencil<float> laplace_stencil<float>(const TexelTopology&, const HaloPlan&,
                                                      const SurfaceOperators&,
                                                      std::span<const double>);
template LaplaceStencil<double> laplace_stencil<double>(const TexelTopology&, const HaloPlan&,
                                                        const SurfaceOperators&,
                                                        std::span<const double>);
template void apply_laplacian<float>(const LaplaceStencil<float>&, const HaloPlan&,
                                     const SurfaceOperators&, const ChartField<float>&,
                                     ChartField<float>&);
template void apply_laplacian<double>(const LaplaceStencil<double>&, const HaloPlan&,
                                      const SurfaceOperators&, const ChartField<double>&,
                                      ChartField<double>&);

}  // namespace rectatlas::pde
