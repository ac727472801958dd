#pragma once
// MaxRects bin packing (J. Jylänki, "A Thousand Ways to Pack the Bin", 2010): the free space of
// a bin is kept as the list of all maximal free rectangles, which may overlap; a block goes to
// the corner of the free rectangle a fit rule prefers, and every free rectangle it cuts is
// replaced by up to four maximal pieces. Internal to atlas::pack.

#include <cstdint>
#include <optional>
#include <vector>

namespace rectatlas::atlas::detail {

struct Box {
  std::int64_t x = 0, y = 0, w = 0, h = 0;
};

//! Where a block goes among the free rectangles that hold it.
enum class FitRule {
  kBestShortSide,  //!< smallest leftover along the shorter side, then the longer
  kBestLongSide,   //!< smallest leftover along the longer side, then the shorter
  kBestArea,       //!< smallest free rectangle, then the shorter leftover
  kBottomLeft,     //!< lowest top edge, then leftmost
};

class MaxRectsBin {
 public:
  MaxRectsBin(std::int64_t width, std::int64_t height);

  //! Places a w × h block, or h × w when `rotate` is allowed and the rule prefers it; the box
  //! it occupies (with w and h swapped when rotated), or nothing when it fits nowhere.
  std::optional<Box> insert(std::int64_t w, std::int64_t h, bool rotate, FitRule rule);

 private:
  void place(const Box& used);

  std::vector<Box> free_;
  std::vector<Box> fresh_;  // pieces cut in the current place(), before pruning
};

}  // namespace rectatlas::atlas::detail
