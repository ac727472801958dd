#include "mesh/edge_table.h"

#include <algorithm>

namespace rectatlas::detail {

EdgeTable build_edge_table(std::span<const std::array<Index, 3>> triangles,
                           std::size_t num_vertices, std::span<const char> removed) {
  const auto live = [&](std::size_t t) { return removed.empty() || removed[t] == 0; };
  // Counting sort of corner-edges by their lower vertex, then a small sort by the higher vertex
  // inside each bucket (buckets have about the vertex valence).
  std::vector<Index> bucket_start(num_vertices + 1, 0);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!live(t)) continue;
    for (int k = 0; k < 3; ++k) {
      const Index a = triangles[t][k];
      const Index b = triangles[t][(k + 1) % 3];
      ++bucket_start[std::min(a, b) + 1];
    }
  }
  for (std::size_t v = 0; v < num_vertices; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<Index> sorted(bucket_start[num_vertices]);
  std::vector<Index> fill(bucket_start.begin(), bucket_start.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!live(t)) continue;
    for (Index k = 0; k < 3; ++k) {
      const Index a = triangles[t][k];
      const Index b = triangles[t][(k + 1) % 3];
      sorted[fill[std::min(a, b)]++] = static_cast<Index>(3 * t) + k;
    }
  }

  EdgeTable table;
  table.incidences.reserve(sorted.size());
  table.start.reserve(sorted.size() / 2 + 2);
  const auto higher = [&](Index c) {
    return std::max(edge_from(triangles, c), edge_to(triangles, c));
  };
  for (std::size_t v = 0; v < num_vertices; ++v) {
    const auto first = sorted.begin() + bucket_start[v];
    const auto last = sorted.begin() + bucket_start[v + 1];
    // Ties broken by corner-edge keep the incidences of each edge in increasing order.
    std::sort(first, last, [&](Index x, Index y) {
      const Index hx = higher(x), hy = higher(y);
      return hx != hy ? hx < hy : x < y;
    });
    for (auto it = first; it != last;) {
      const Index h = higher(*it);
      auto end = it;
      while (end != last && higher(*end) == h) table.incidences.push_back(*end++);
      table.start.push_back(static_cast<Index>(table.incidences.size()));
      it = end;
    }
  }
  return table;
}

}  // namespace rectatlas::detail
