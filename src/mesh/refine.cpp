#include <rectatlas/error.h>
#include <rectatlas/geometry.h>
#include <rectatlas/refine.h>

#include <fmt/format.h>

#include <cmath>
#include <queue>
#include <utility>

namespace rectatlas::mesh {

RefineResult bisect_long_edges(Mesh& mesh, double max_length, std::size_t max_faces) {
  if (!(max_length > 0.0) || !std::isfinite(max_length))
    throw UsageError(fmt::format(
        "bisect_long_edges: max_length must be positive and finite, not {}", max_length));
  RefineResult result;
  // Longest first (Rivara's longest-edge bisection): splitting a triangle's longest edge never
  // makes its angles smaller than half of what they were, so thin triangles do not get thinner.
  using Item = std::pair<double, Index>;
  const auto later = [](const Item& a, const Item& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  };
  std::priority_queue<Item, std::vector<Item>, decltype(later)> queue(later);
  const auto offer = [&](Index e) {
    const double length = edge_length(mesh, Edge(e));
    if (length > max_length) queue.emplace(length, e);
  };
  for (Edge e : mesh.edges()) offer(e.idx());
  while (!queue.empty()) {
    const auto [length, e] = queue.top();
    queue.pop();
    // An entry is stale once its edge was split (halfedge(e, 0) then ends at the new vertex).
    if (edge_length(mesh, Edge(e)) != length) continue;
    if (mesh.num_faces() + 2 > max_faces)
      throw UsageError(fmt::format(
          "bisect_long_edges: the mesh would grow beyond {} faces; choose a longer max_length",
          max_faces));
    const std::size_t first_new = mesh.num_edges();
    mesh.split_edge(Edge(e), 0.5);
    ++result.edges_split;
    offer(e);
    for (std::size_t n = first_new; n < mesh.num_edges(); ++n) offer(static_cast<Index>(n));
  }
  return result;
}

}  // namespace rectatlas::mesh
