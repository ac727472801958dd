#pragma once
//! \file halo.h
//! \brief Halo exchange (Carr et al. 2006, §7: "we copy a border of texels from neighboring
//! patches between each iteration"): every halo slot of every chart filled from the core sample
//! of the chart across, found by following the side runs' frame changes, vectors turned by the
//! same quarter turns; and sync(), which makes every copy of a shared sample its owner's value.
//!
//! Rules (docs/pde.md): a halo texel straight out from a side goes across the run that holds its
//! position (the first of two at a run end), on through as many charts as it takes (a chart
//! thinner than the halo). A diagonal texel beyond a chart corner is reached two ways, across
//! either side at the corner: where both give the same sample (a regular star, T-junctions
//! included) that is its source; where they differ (an extraordinary vertex: the grid has no
//! such texel) it is the mean of the two, as the paper averages the texels that meet there. At
//! the mesh boundary a texel is mirrored across the side (Neumann: an even extension; a tangent
//! vector's normal component changes sign) or set to a fixed value (Dirichlet).

#include <rectatlas/pde/grid.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include <rectatlas/mesh/parallel.h>

namespace rectatlas::pde {

enum class Boundary : std::uint8_t {
  kMirror,     //!< Neumann: the halo mirrors the chart across the mesh boundary
  kDirichlet,  //!< the halo beyond the mesh boundary holds exchange()'s `fixed` value
};

struct HaloOptions {
  Boundary boundary = Boundary::kMirror;
};

//! How a texel-frame tangent vector changes from source to halo slot: v' = m · v, entries −1, 0, 1.
using Turn = std::array<std::int8_t, 4>;  // row major

//! What exchange() and sync() do, per slot: built once per layout.
struct HaloPlan {
  std::shared_ptr<const GridLayout> layout;
  HaloOptions options;
  //! Slots copied from one core slot: dst ← turn · src.
  std::vector<std::size_t> copy_dst, copy_src;
  std::vector<Turn> copy_turn;
  //! Slots at extraordinary vertices: dst ← mean of turn · src over its sources.
  std::vector<std::size_t> mean_dst;
  std::vector<std::size_t> mean_first;  //!< per mean slot, into mean_src; one past the last
  std::vector<std::size_t> mean_src;
  std::vector<Turn> mean_turn;
  //! Slots beyond the mesh boundary under Boundary::kDirichlet.
  std::vector<std::size_t> fixed_dst;
  //! Core slots of non-owner copies, and their owners' slots.
  std::vector<std::size_t> sync_dst, sync_src;
  //! Per surface sample, its owner's slot.
  std::vector<std::size_t> owner_slot;
  //! Per surface sample id of each core slot (kNoSample in the halo and the row padding).
  std::vector<std::size_t> sample_of_slot;
  //! Halo slots that no route reached within the hop limit and took the nearest core sample of
  //! their own chart (0 on every atlas we know).
  std::size_t unresolved = 0;
};

inline constexpr std::size_t kNoSample = static_cast<std::size_t>(-1);

//! The plan of a layout over a topology.
HaloPlan halo_plan(const TexelTopology& topology, const std::shared_ptr<const GridLayout>& layout,
                   const HaloOptions& options = {});

namespace detail {
template <class T>
T turned(const T& v, const Turn& m, bool tangent) {
  if constexpr (std::is_arithmetic_v<T>) {
    (void)m;
    (void)tangent;
    return v;
  } else {
    if (!tangent) return v;
    T out = v;
    out[0] = m[0] * v[0] + m[1] * v[1];
    out[1] = m[2] * v[0] + m[3] * v[1];
    return out;
  }
}
}  // namespace detail

//! Makes every copy of a shared sample equal to its owner's value (bitwise).
//! Like exchange(), it runs in the caller's task arena (a per-step kernel: make one
//! tbb::task_arena for a whole run, not one per call).
template <class T>
void sync(const HaloPlan& plan, ChartField<T>& f) {
  T* v = f.values.data();
  mesh::parallel_for(plan.sync_dst.size(), std::size_t{4096},
                     [&](std::size_t n) { v[plan.sync_dst[n]] = v[plan.sync_src[n]]; });
}

//! Fills every halo slot from the core (which it only reads): bitwise copies, turned by the
//! frame change when `tangent` (T a 2-vector of texel-frame components). Call sync() first where
//! the copies of shared samples may differ. Runs in the caller's task arena; the result does
//! not depend on the thread count.
template <class T>
void exchange(const HaloPlan& plan, ChartField<T>& f, bool tangent = false,
              const T& fixed = zero<T>()) {
  T* v = f.values.data();
  mesh::parallel_for(plan.copy_dst.size(), std::size_t{4096}, [&](std::size_t n) {
    v[plan.copy_dst[n]] = detail::turned(v[plan.copy_src[n]], plan.copy_turn[n], tangent);
  });
  mesh::parallel_for(plan.mean_dst.size(), std::size_t{256}, [&](std::size_t n) {
    const std::size_t a = plan.mean_first[n], b = plan.mean_first[n + 1];
    T sum = detail::turned(v[plan.mean_src[a]], plan.mean_turn[a], tangent);
    for (std::size_t s = a + 1; s < b; ++s)
      sum = sum + detail::turned(v[plan.mean_src[s]], plan.mean_turn[s], tangent);
    using Scalar = scalar_t<T>;
    v[plan.mean_dst[n]] = sum * (Scalar(1) / static_cast<Scalar>(b - a));
  });
  for (std::size_t d : plan.fixed_dst) v[d] = fixed;
}

}  // namespace rectatlas::pde
