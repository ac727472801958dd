#include <rectatlas/chart/border_table.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>

namespace rectatlas::chart {
namespace {

// Where a loop step lies on its rectangle: its side, and the span along the side's axis.
struct Placed {
  Side side;
  std::int64_t begin;
  bool increasing;  // whether walking the step counter-clockwise increases the axis coordinate
};

Placed place_step(std::int64_t offset, std::int64_t texels, const ChartRectangle& r, Index chart) {
  const std::int64_t w = r.width, h = r.height;
  const std::int64_t starts[4] = {0, w, w + h, 2 * w + h};
  const std::int64_t lengths[4] = {w, h, w, h};
  for (int s = 0; s < 4; ++s) {
    const std::int64_t p = offset - starts[s];
    if (p < 0 || p + texels > lengths[s]) continue;
    // Counter-clockwise, the bottom and right sides run along their axes, top and left against.
    if (s < 2) return {static_cast<Side>(s), p, true};
    return {static_cast<Side>(s), lengths[s] - p - texels, false};
  }
  throw MethodError(
      fmt::format("border table: a step of chart {} at offset {} ({} texels) "
                  "straddles a corner",
                  chart, offset, texels));
}

}  // namespace

std::string_view side_name(Side side) {
  switch (side) {
    case Side::kBottom:
      return "bottom";
    case Side::kRight:
      return "right";
    case Side::kTop:
      return "top";
    case Side::kLeft:
      return "left";
  }
  return "?";
}

std::array<std::int64_t, 2> side_sample(Side side, std::int64_t along, const ChartRectangle& r) {
  switch (side) {
    case Side::kBottom:
      return {along, 0};
    case Side::kRight:
      return {r.width, along};
    case Side::kTop:
      return {along, r.height};
    case Side::kLeft:
      return {0, along};
  }
  return {0, 0};
}

BorderTable border_table(const ChartSet& cs) {
  const Borders& b = cs.borders;
  struct StepAt {
    Index chart = kInvalidIndex;
    Placed placed{};
  };
  // Per segment, where its forward and its reversed step lie.
  std::vector<StepAt> forward(b.segments.size()), backward(b.segments.size());
  for (Index k = 0; k < b.loops.size(); ++k) {
    const std::vector<std::int64_t> offsets = step_offsets(b, k, cs.rectangles[k]);
    for (std::size_t i = 0; i < b.loops[k].size(); ++i) {
      const LoopStep& st = b.loops[k][i];
      const Placed p = place_step(offsets[i], b.segments[st.segment].texels, cs.rectangles[k], k);
      (st.reversed ? backward : forward)[st.segment] = {k, p};
    }
  }
  BorderTable table(b.loops.size());
  for (Index s = 0; s < b.segments.size(); ++s) {
    const Segment& sg = b.segments[s];
    const bool shared = sg.other_chart != kInvalidIndex;
    if (forward[s].chart == kInvalidIndex || (shared && backward[s].chart == kInvalidIndex))
      throw MethodError(
          fmt::format("border table: segment {} of chart {} lacks a side", s, sg.chart));
    const auto add = [&](const StepAt& self, const StepAt* other) {
      BorderRun run;
      run.side = self.placed.side;
      run.begin = self.placed.begin;
      run.texels = sg.texels;
      run.segment = s;
      if (other != nullptr) {
        run.neighbour = other->chart;
        run.neighbour_side = other->placed.side;
        run.neighbour_begin = other->placed.begin;
        // The two sides walk the segment in opposite directions, so the axes agree exactly when
        // one side's counter-clockwise walk runs along its axis and the other's against it.
        run.reversed = self.placed.increasing == other->placed.increasing;
      }
      table[self.chart].push_back(run);
    };
    add(forward[s], shared ? &backward[s] : nullptr);
    if (shared) add(backward[s], &forward[s]);
  }
  for (auto& runs : table)
    std::sort(runs.begin(), runs.end(), [](const BorderRun& x, const BorderRun& y) {
      return x.side != y.side ? x.side < y.side : x.begin < y.begin;
    });
  return table;
}

}  // namespace rectatlas::chart
