#include "atlas/skyline.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <numeric>

namespace rectatlas::atlas::detail {

SkylinePacker::SkylinePacker(const std::vector<BlockSize>& blocks, const SkylineOptions& o)
    : rotate_(o.rotate), lower_tops_(o.lower_tops), level_slack_(o.level_slack) {
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    entries_.push_back({blocks[k].w, blocks[k].h, k});
    if (o.rotate && blocks[k].w != blocks[k].h) entries_.push_back({blocks[k].h, blocks[k].w, k});
  }
  std::sort(entries_.begin(), entries_.end(), [&](const Entry& a, const Entry& b) {
    if (a.w != b.w) return a.w > b.w;
    if (a.h != b.h) return a.h > b.h;
    return a.block < b.block;
  });
  first_.assign(blocks.size(), 0);
  second_.assign(blocks.size(), std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const std::size_t k = entries_[i].block;
    if (second_[k] == std::numeric_limits<std::size_t>::max()) {
      first_[k] = second_[k] = i;
    } else {
      second_[k] = i;
    }
  }
}

std::size_t SkylinePacker::alive(std::size_t i) {
  std::size_t r = i;
  while (next_[r] != r) r = next_[r];
  while (next_[i] != r) {  // path compression
    const std::size_t n = next_[i];
    next_[i] = r;
    i = n;
  }
  return r;
}

std::int64_t SkylinePacker::pack(std::int64_t width, std::vector<Box>& at) {
  at.assign(first_.size(), Box{});
  next_.resize(entries_.size() + 1);
  std::iota(next_.begin(), next_.end(), 0);
  sky_.assign(1, {0, width, 0});
  std::int64_t top = 0;
  std::size_t left = first_.size();
  // Joins segment i with its neighbours of the same height.
  const auto merge = [&](std::size_t i) {
    if (i + 1 < sky_.size() && sky_[i + 1].y == sky_[i].y) {
      sky_[i].w += sky_[i + 1].w;
      sky_.erase(sky_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    }
    if (i > 0 && sky_[i - 1].y == sky_[i].y) {
      sky_[i - 1].w += sky_[i].w;
      sky_.erase(sky_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  };
  while (left > 0) {
    std::size_t lo = 0;
    for (std::size_t i = 1; i < sky_.size(); ++i)
      if (sky_[i].y < sky_[lo].y) lo = i;
    const Segment s = sky_[lo];
    const auto fits = std::partition_point(entries_.begin(), entries_.end(),
                                           [&](const Entry& e) { return e.w > s.w; });
    std::size_t best = alive(static_cast<std::size_t>(fits - entries_.begin()));
    constexpr std::int64_t kWall = std::numeric_limits<std::int64_t>::max();
    const std::int64_t left_y = lo > 0 ? sky_[lo - 1].y : kWall;
    const std::int64_t right_y = lo + 1 < sky_.size() ? sky_[lo + 1].y : kWall;
    if (level_slack_ > 0.0 && best < entries_.size()) {
      const auto miss = [&](const Entry& e) {
        std::int64_t m = kWall;
        for (const std::int64_t level : {left_y, right_y})
          if (level != kWall) m = std::min(m, std::abs(s.y + e.h - level));
        return m;
      };
      const auto least = static_cast<std::int64_t>(static_cast<double>(entries_[best].w) -
                                                   level_slack_ * static_cast<double>(s.w));
      std::int64_t best_miss = miss(entries_[best]);
      for (std::size_t i = alive(best + 1); i < entries_.size() && entries_[i].w >= least;
           i = alive(i + 1))
        if (const std::int64_t m = miss(entries_[i]); m < best_miss) {
          best_miss = m;
          best = i;
        }
    }
    if (best == entries_.size()) {
      if (left_y == kWall && right_y == kWall) return -1;  // nothing fits the whole strip
      sky_[lo].y = std::min(left_y, right_y);
      merge(lo);
      continue;
    }
    const Entry e = entries_[best];
    next_[first_[e.block]] = first_[e.block] + 1;
    next_[second_[e.block]] = second_[e.block] + 1;
    --left;
    // Walls count as the tallest neighbours.
    const bool right = right_y > left_y;
    const std::int64_t x = right ? s.x + s.w - e.w : s.x;
    at[e.block] = {x, s.y, e.w, e.h};
    top = std::max(top, s.y + e.h);
    const Segment placed{x, e.w, s.y + e.h};
    if (e.w == s.w) {
      sky_[lo] = placed;
      merge(lo);
    } else if (right) {
      sky_[lo].w -= e.w;
      sky_.insert(sky_.begin() + static_cast<std::ptrdiff_t>(lo) + 1, placed);
      merge(lo + 1);
    } else {
      sky_[lo] = {s.x + e.w, s.w - e.w, s.y};
      sky_.insert(sky_.begin() + static_cast<std::ptrdiff_t>(lo), placed);
      merge(lo);
    }
  }
  return lower_tops_ ? lower_tops(width, at) : top;
}

void SkylinePacker::set_level(std::int64_t x, std::int64_t w, std::int64_t y) {
  std::vector<Segment> out;
  out.reserve(sky_.size() + 2);
  const auto push = [&](Segment s) {
    if (s.w <= 0) return;
    if (!out.empty() && out.back().y == s.y)
      out.back().w += s.w;
    else
      out.push_back(s);
  };
  bool done = false;
  for (const Segment& s : sky_) {
    const std::int64_t end = s.x + s.w;
    if (end <= x || s.x >= x + w) {
      if (s.x >= x + w && !done) {
        push({x, w, y});
        done = true;
      }
      push(s);
      continue;
    }
    push({s.x, x - s.x, s.y});
    if (!done) {
      push({x, w, y});
      done = true;
    }
    push({x + w, end - x - w, s.y});
  }
  if (!done) push({x, w, y});
  sky_.swap(out);
}

std::int64_t SkylinePacker::lower_tops(std::int64_t width, std::vector<Box>& at) {
  for (std::size_t round = 0; round < at.size(); ++round) {
    std::size_t k = 0;
    for (std::size_t i = 1; i < at.size(); ++i)
      if (at[i].y + at[i].h > at[k].y + at[k].h) k = i;
    const Box old = at[k];
    // Nothing lies on the highest block, and it sat on a flat stretch of the skyline.
    set_level(old.x, old.w, old.y);
    Box best = old;
    for (int turn = 0; turn < (rotate_ && old.w != old.h ? 2 : 1); ++turn) {
      const std::int64_t w = turn == 0 ? old.w : old.h, h = turn == 0 ? old.h : old.w;
      for (const Segment& s : sky_)
        for (const std::int64_t x : {s.x, s.x + s.w - w}) {
          if (x < 0 || x + w > width) continue;
          std::int64_t y = 0;
          for (const Segment& t : sky_)
            if (t.x < x + w && x < t.x + t.w) y = std::max(y, t.y);
          if (y + h < best.y + best.h) best = {x, y, w, h};
        }
    }
    at[k] = best;
    set_level(best.x, best.w, best.y + best.h);
    if (best.y + best.h == old.y + old.h) break;
  }
  std::int64_t top = 0;
  for (const Box& b : at) top = std::max(top, b.y + b.h);
  return top;
}

}  // namespace rectatlas::atlas::detail
