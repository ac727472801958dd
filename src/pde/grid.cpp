// Grid layouts: each chart's rows padded to a multiple of 8 values, the charts one after another.

#include <rectatlas/mesh/error.h>
#include <rectatlas/pde/grid.h>

#include <fmt/format.h>

namespace rectatlas::pde {

std::shared_ptr<const GridLayout> grid_layout(const TexelTopology& t, int halo) {
  if (halo < 1 || halo > 4)
    throw UsageError(fmt::format("chart grids: halo {} is not 1 … 4", halo));
  auto l = std::make_shared<GridLayout>();
  l->halo = halo;
  l->offset.push_back(0);
  for (const chart::ChartRectangle& r : t.rectangles) {
    l->width.push_back(r.width);
    l->height.push_back(r.height);
    const auto row = static_cast<std::size_t>(r.width + 1 + 2 * std::int64_t{halo});
    l->stride.push_back((row + 7) / 8 * 8);
    l->offset.push_back(l->offset.back() +
                        l->stride.back() *
                            static_cast<std::size_t>(r.height + 1 + 2 * std::int64_t{halo}));
  }
  return l;
}

}  // namespace rectatlas::pde
