#pragma once
// Disjoint sets over 0 .. n-1 with path halving; the smaller root wins, so results depend only
// on the order of the unions, never on addresses.

#include <rectatlas/mesh/handle.h>

#include <numeric>
#include <utility>
#include <vector>

namespace rectatlas::detail {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  Index find(Index x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  //! Joins the sets; true when they were different.
  bool unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
    return true;
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace rectatlas::detail
