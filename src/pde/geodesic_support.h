#pragma once
// What the march (geodesics.cpp) and the path (geodesic_path.cpp) share: every copy slot of a
// surface sample, a slot's chart and texel, and where a source lies on the grids.

#include <rectatlas/pde/geodesics.h>

#include <algorithm>
#include <cstddef>
#include <tuple>
#include <vector>

namespace rectatlas::pde::detail {

//! Per surface sample, the core slots of its copies (the owner's first): slot[start[p] …].
struct SampleCopies {
  std::vector<std::size_t> start, slot;
};
SampleCopies sample_copies(const HaloPlan& plan);

//! The chart and texel (i, j) of a slot of the layout.
inline std::tuple<Index, std::int64_t, std::int64_t> slot_texel(const GridLayout& l,
                                                                std::size_t slot) {
  const auto it = std::upper_bound(l.offset.begin(), l.offset.end(), slot);
  const auto k = static_cast<Index>(it - l.offset.begin() - 1);
  const std::size_t rem = slot - l.offset[k];
  return {k, static_cast<std::int64_t>(rem % l.stride[k]) - l.halo,
          static_cast<std::int64_t>(rem / l.stride[k]) - l.halo};
}

//! A source on the grids: its 3D point, its chart and texel coordinates there (clamped to the
//! rectangle), and the sample nearest it in that chart.
struct Located {
  Eigen::Vector3d point;
  Index chart = kInvalidIndex;
  Eigen::Vector2d uv;
  std::size_t sample = 0;
};
//! \throws UsageError for a vertex or face out of range or weights that are not a point.
Located locate(const ChartGrids& g, const chart::ChartSet& charts, const GeodesicSource& s,
               const char* what);

}  // namespace rectatlas::pde::detail
