#pragma once
//! \file grid.h
//! \brief Chart grids: a field with chart k's (w+1) × (h+1) samples in its own texel frame,
//! padded by a halo of r rings, every chart's rows contiguous, in one buffer.
//!
//! Chart k's sample (i, j), −r ≤ i ≤ w + r, −r ≤ j ≤ h + r, is at
//! offset[k] + (j + r)·stride[k] + (i + r): a stencil loop over a row reads neighbours at ±1
//! and ±stride and vectorizes. Rows are padded to a multiple of 8 values. The *core* of a chart
//! is its samples 0 ≤ i ≤ w, 0 ≤ j ≤ h; the rest is its halo, filled by exchange() (halo.h).

#include <rectatlas/mesh/parallel.h>
#include <rectatlas/pde/topology.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

namespace rectatlas::pde {

//! The scalar of a field value: T itself, or an Eigen vector's Scalar.
template <class T, class = void>
struct ScalarOf {
  using type = T;
};
template <class T>
struct ScalarOf<T, std::void_t<typename T::Scalar>> {
  using type = typename T::Scalar;
};
template <class T>
using scalar_t = typename ScalarOf<T>::type;

//! Zero of a field value (Eigen's vectors are not zeroed by T{}).
template <class T>
T zero() {
  if constexpr (std::is_arithmetic_v<T>)
    return T(0);
  else
    return T::Zero();
}

struct GridLayout {
  int halo = 1;                      //!< r, 1 … 4
  std::vector<std::int64_t> width;   //!< w per chart
  std::vector<std::int64_t> height;  //!< h per chart
  std::vector<std::size_t> stride;   //!< values per row, per chart
  std::vector<std::size_t> offset;   //!< first value per chart, and one past the last chart

  std::size_t num_charts() const { return width.size(); }
  std::size_t size() const { return offset.back(); }
  std::size_t index(Index k, std::int64_t i, std::int64_t j) const {
    return offset[k] + static_cast<std::size_t>(j + halo) * stride[k] +
           static_cast<std::size_t>(i + halo);
  }
  bool in_core(Index k, std::int64_t i, std::int64_t j) const {
    return i >= 0 && j >= 0 && i <= width[k] && j <= height[k];
  }
};

//! fn(k, i, j, slot) for every core slot of every chart, the charts in parallel (in the caller's
//! task arena); each call should write only its own slot.
template <class Fn>
void for_each_core(const GridLayout& l, Fn&& fn) {
  mesh::parallel_for(l.num_charts(), 1, [&](std::size_t c) {
    const auto k = static_cast<Index>(c);
    for (std::int64_t j = 0; j <= l.height[k]; ++j)
      for (std::int64_t i = 0; i <= l.width[k]; ++i) fn(k, i, j, l.index(k, i, j));
  });
}

//! The layout of a topology's charts with a halo of `halo` rings.
//! \throws UsageError when halo is outside 1 … 4.
std::shared_ptr<const GridLayout> grid_layout(const TexelTopology& topology, int halo);

//! One value of type T (float, double, or a small fixed Eigen vector) per grid slot.
template <class T>
struct ChartField {
  std::shared_ptr<const GridLayout> layout;
  std::vector<T> values;

  ChartField() = default;
  explicit ChartField(std::shared_ptr<const GridLayout> l, const T& fill = zero<T>())
      : layout(std::move(l)), values(layout->size(), fill) {}

  T& at(Index k, std::int64_t i, std::int64_t j) { return values[layout->index(k, i, j)]; }
  const T& at(Index k, std::int64_t i, std::int64_t j) const {
    return values[layout->index(k, i, j)];
  }
};

}  // namespace rectatlas::pde
