#pragma once
// Best-fit skyline strip packing (E. K. Burke, G. Kendall, G. Whitwell, "A new placement
// heuristic for the orthogonal stock-cutting problem", Operations Research 52(4), 2004): the
// packed region's top is a skyline; its lowest segment gets the block, in either orientation,
// whose width fills it best (of equal widths the taller), placed against the taller neighbour
// (walls count as the tallest), and when none fits the segment is raised to its lower
// neighbour (the space below is lost). Unlike fixed-order packers it picks the next block by
// the gap, which suits charts of similar sizes. Internal to atlas::pack.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "atlas/maxrects.h"

namespace rectatlas::atlas::detail {

struct BlockSize {
  std::int64_t w = 0, h = 0;
};

struct SkylineOptions {
  bool rotate = true;  //!< blocks may be turned a quarter turn
  //! Blocks at most this fraction of the segment narrower than the best fit compete with it:
  //! the one whose top comes closest to a neighbour's level wins, so the skyline stays flat.
  double level_slack = 0.0;
  //! Afterwards, the block with the highest top is moved, turned if that helps, to the spot on
  //! the skyline where its top is lowest, as long as that lowers it (Burke et al.'s tower fix).
  bool lower_tops = true;
};

//! Packs blocks into strips of any width; the blocks are sorted once for all the widths.
class SkylinePacker {
 public:
  SkylinePacker(const std::vector<BlockSize>& blocks, const SkylineOptions& options);

  //! Packs every block into a strip `width` wide, from the floor up. `at[k]` gets block k's
  //! box (w and h swapped when turned); returns the height used, or -1 when some block is
  //! wider than the strip in every allowed orientation.
  std::int64_t pack(std::int64_t width, std::vector<Box>& at);

 private:
  struct Entry {
    std::int64_t w, h;
    std::size_t block;
  };
  struct Segment {
    std::int64_t x, w, y;
  };
  std::size_t alive(std::size_t i);  // the first entry at or after i not yet placed
  void set_level(std::int64_t x, std::int64_t w, std::int64_t y);  // the skyline over [x, x+w)
  std::int64_t lower_tops(std::int64_t width, std::vector<Box>& at);

  std::vector<Entry> entries_;  // every allowed orientation, widest first, then tallest
  std::vector<std::size_t> next_;
  std::vector<std::size_t> first_, second_;  // per block, its entries (second_ = first_ if one)
  std::vector<Segment> sky_;
  bool rotate_, lower_tops_;
  double level_slack_;
};

}  // namespace rectatlas::atlas::detail
