#include "atlas/maxrects.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace rectatlas::atlas::detail {
namespace {

bool contains(const Box& a, const Box& b) {
  return b.x >= a.x && b.y >= a.y && b.x + b.w <= a.x + a.w && b.y + b.h <= a.y + a.h;
}

bool intersects(const Box& a, const Box& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

using Score = std::pair<std::int64_t, std::int64_t>;  // smaller is better, lexicographically

Score score(const Box& f, std::int64_t w, std::int64_t h, FitRule rule) {
  const std::int64_t dw = f.w - w, dh = f.h - h;
  switch (rule) {
    case FitRule::kBestShortSide:
      return {std::min(dw, dh), std::max(dw, dh)};
    case FitRule::kBestLongSide:
      return {std::max(dw, dh), std::min(dw, dh)};
    case FitRule::kBestArea:
      return {f.w * f.h - w * h, std::min(dw, dh)};
    case FitRule::kBottomLeft:
      return {f.y + h, f.x};
  }
  return {0, 0};
}

}  // namespace

MaxRectsBin::MaxRectsBin(std::int64_t width, std::int64_t height) {
  if (width > 0 && height > 0) free_.push_back({0, 0, width, height});
}

std::optional<Box> MaxRectsBin::insert(std::int64_t w, std::int64_t h, bool rotate, FitRule rule) {
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  Score best{kMax, kMax};
  std::optional<Box> at;
  for (const Box& f : free_) {
    if (f.w >= w && f.h >= h) {
      const Score s = score(f, w, h, rule);
      if (s < best) {
        best = s;
        at = Box{f.x, f.y, w, h};
      }
    }
    if (rotate && w != h && f.w >= h && f.h >= w) {
      const Score s = score(f, h, w, rule);
      if (s < best) {
        best = s;
        at = Box{f.x, f.y, h, w};
      }
    }
  }
  if (at) place(*at);
  return at;
}

void MaxRectsBin::place(const Box& used) {
  fresh_.clear();
  const auto add_piece = [&](const Box& p) {
    for (const Box& q : fresh_)
      if (contains(q, p)) return;
    std::erase_if(fresh_, [&](const Box& q) { return contains(p, q); });
    fresh_.push_back(p);
  };
  std::size_t kept = 0;
  for (std::size_t i = 0; i < free_.size(); ++i) {
    const Box f = free_[i];
    if (!intersects(f, used)) {
      free_[kept++] = f;
      continue;
    }
    if (used.x > f.x) add_piece({f.x, f.y, used.x - f.x, f.h});
    if (used.x + used.w < f.x + f.w)
      add_piece({used.x + used.w, f.y, f.x + f.w - used.x - used.w, f.h});
    if (used.y > f.y) add_piece({f.x, f.y, f.w, used.y - f.y});
    if (used.y + used.h < f.y + f.h)
      add_piece({f.x, used.y + used.h, f.w, f.y + f.h - used.y - used.h});
  }
  free_.resize(kept);
  // The untouched rectangles are maximal among themselves, and none lies inside a piece (each
  // piece lies inside a rectangle that was maximal), so only pieces inside them are dropped.
  for (const Box& p : fresh_) {
    const bool inside =
        std::any_of(free_.begin(), free_.begin() + static_cast<std::ptrdiff_t>(kept),
                    [&](const Box& f) { return contains(f, p); });
    if (!inside) free_.push_back(p);
  }
}

}  // namespace rectatlas::atlas::detail
