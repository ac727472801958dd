#pragma once
// Spatial hash of half-edges in the parameter domains of clusters (the paper's quadtree, §4.3):
// a uniform grid per cluster, keyed by (cluster, kind, cell), rebuilt for every growth.

#include <rectatlas/mesh/handle.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace rectatlas::cluster::detail {

enum class GridKind : std::uint64_t { kBoundary = 0, kFinal = 1 };

//! A half-edge with the segment it was inserted with: queries test the geometry without reading
//! the mesh, which they do only for the few entries that pass.
struct GridEntry {
  Index h;
  Eigen::Vector2d a, b;
};

class EdgeGrid {
 public:
  explicit EdgeGrid(double cell) : inv_cell_(1.0 / cell) {}

  void clear() { cells_.clear(); }

  //! Registers h under every cell the segment a-b overlaps.
  void insert(Index cluster, GridKind kind, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              Index h) {
    for_cells(a.cwiseMin(b), a.cwiseMax(b), [&](std::int64_t x, std::int64_t y) {
      cells_[key(cluster, kind, x, y)].push_back({h, a, b});
    });
  }

  //! Removes h from the cells of the segment a-b it was inserted with.
  void erase(Index cluster, GridKind kind, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             Index h) {
    for_cells(a.cwiseMin(b), a.cwiseMax(b), [&](std::int64_t x, std::int64_t y) {
      const auto it = cells_.find(key(cluster, kind, x, y));
      if (it == cells_.end()) return;
      auto& list = it->second;
      for (std::size_t i = 0; i < list.size(); ++i)
        if (list[i].h == h) {
          list[i] = list.back();
          list.pop_back();
          break;
        }
    });
  }

  //! Calls fn(entry) for the half-edges registered in the cells overlapping [lo, hi]; a half-edge
  //! in several of those cells is visited once per cell.
  template <class Fn>
  void query(Index cluster, GridKind kind, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
             Fn&& fn) const {
    for_cells(lo, hi, [&](std::int64_t x, std::int64_t y) {
      const auto it = cells_.find(key(cluster, kind, x, y));
      if (it == cells_.end()) return;
      for (const GridEntry& e : it->second) fn(e);
    });
  }

 private:
  template <class Fn>
  void for_cells(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Fn&& fn) const {
    const auto x0 = static_cast<std::int64_t>(std::floor(lo.x() * inv_cell_));
    const auto x1 = static_cast<std::int64_t>(std::floor(hi.x() * inv_cell_));
    const auto y0 = static_cast<std::int64_t>(std::floor(lo.y() * inv_cell_));
    const auto y1 = static_cast<std::int64_t>(std::floor(hi.y() * inv_cell_));
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y) fn(x, y);
  }

  static std::uint64_t key(Index cluster, GridKind kind, std::int64_t x, std::int64_t y) {
    // 21 bits per coordinate (cells are about two edge lengths wide), 1 for the kind, 21 for the
    // cluster; collisions only merge cells, which costs a little time, never a wrong answer,
    // since callers test the geometry of every half-edge they are given.
    constexpr std::uint64_t kMask = (1ULL << 21) - 1;
    return (static_cast<std::uint64_t>(cluster) & kMask) << 43 |
           static_cast<std::uint64_t>(kind) << 42 | (static_cast<std::uint64_t>(x) & kMask) << 21 |
           (static_cast<std::uint64_t>(y) & kMask);
  }

  double inv_cell_;
  std::unordered_map<std::uint64_t, std::vector<GridEntry>> cells_;
};

}  // namespace rectatlas::cluster::detail
