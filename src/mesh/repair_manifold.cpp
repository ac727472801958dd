// Duplicate faces, non-manifold edges and vertices, and orientation (mesh::repair()).

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <numeric>
#include <unordered_map>

#include <rectatlas/mesh/union_find.h>
#include "mesh/edge_table.h"
#include "mesh/repair_internal.h"

namespace rectatlas::detail {
namespace {

Index other_vertex(const std::array<Index, 3>& t, Index a, Index b) {
  for (Index v : t)
    if (v != a && v != b) return v;
  return kInvalidIndex;
}

Index position_of(const std::array<Index, 3>& t, Index v) {
  return t[0] == v ? 0 : t[1] == v ? 1 : 2;
}

// Removes from `table` the incidences of removed triangles, in place.
void drop_removed(EdgeTable& table, const std::vector<char>& removed) {
  std::size_t out = 0;
  std::vector<Index> start{0};
  start.reserve(table.start.size());
  for (std::size_t e = 0; e < table.num_edges(); ++e) {
    for (Index c : table.edge(e))
      if (removed[c / 3] == 0) table.incidences[out++] = c;
    if (out > start.back()) start.push_back(static_cast<Index>(out));
  }
  table.incidences.resize(out);
  table.start = std::move(start);
}

// Same vertex set as an earlier triangle: both share all three edges, so compare the third
// vertex of every pair on an edge. Keeps the earlier one, marking the later removed.
void remove_duplicates(RepairTriangles& tris, EdgeTable& table, const mesh::RepairOptions& options,
                       mesh::ValidationReport& found) {
  const auto& tv = tris.vertices;
  Index first_duplicate = kInvalidIndex, first_original = kInvalidIndex;
  for (std::size_t e = 0; e < table.num_edges(); ++e) {
    const auto inc = table.edge(e);
    if (inc.size() < 2) continue;
    const Index a = edge_from(tv, inc[0]);
    const Index b = edge_to(tv, inc[0]);
    for (std::size_t i = 0; i < inc.size(); ++i)
      for (std::size_t j = i + 1; j < inc.size(); ++j) {
        const Index ti = inc[i] / 3, tj = inc[j] / 3;
        if (tris.removed[ti] == 0 && tris.removed[tj] == 0 &&
            other_vertex(tv[ti], a, b) == other_vertex(tv[tj], a, b)) {
          tris.removed[tj] = 1;
          ++found.duplicate_faces;
          if (tj < first_duplicate) {
            first_duplicate = tj;
            first_original = ti;
          }
        }
      }
  }
  if (options.strict && first_duplicate != kInvalidIndex)
    throw InputError(options.source, 0, fmt::format("face {}", tris.source_face[first_duplicate]),
                     fmt::format("triangle ({}, {}, {}) repeats face {} (duplicate; rejected by "
                                 "--strict)",
                                 tv[first_duplicate][0], tv[first_duplicate][1],
                                 tv[first_duplicate][2], tris.source_face[first_original]));
  if (found.duplicate_faces > 0) drop_removed(table, tris.removed);
}

// partner[c]: the other corner-edge of c's edge when that edge is manifold. Counts the
// inconsistent and the non-manifold edges.
std::vector<Index> pair_manifold_edges(const RepairTriangles& tris, const EdgeTable& table,
                                       const mesh::RepairOptions& options,
                                       mesh::ValidationReport& found) {
  const auto& tv = tris.vertices;
  std::vector<Index> partner(3 * tv.size(), kInvalidIndex);
  for (std::size_t e = 0; e < table.num_edges(); ++e) {
    const auto inc = table.edge(e);
    if (inc.size() == 2) {
      partner[inc[0]] = inc[1];
      partner[inc[1]] = inc[0];
      if (edge_from(tv, inc[0]) == edge_from(tv, inc[1])) ++found.inconsistent_edges;
    } else if (inc.size() > 2) {
      ++found.nonmanifold_edges;
      if (options.strict)
        throw InputError(options.source, 0, fmt::format("face {}", tris.source_face[inc[0] / 3]),
                         fmt::format("edge ({}, {}) is shared by {} faces (non-manifold; "
                                     "rejected by --strict)",
                                     edge_from(tv, inc[0]), edge_to(tv, inc[0]), inc.size()));
    }
  }
  return partner;
}

// Orientation: breadth-first over manifold edges; a neighbour whose shared edge runs the same
// way must flip relative to its parent. A contradiction means the component is non-orientable.
// Per triangle, 1 where it is flipped: each component keeps the orientation most of its faces
// already have.
std::vector<char> orient_components(const RepairTriangles& tris, const std::vector<Index>& partner,
                                    const mesh::RepairOptions& options,
                                    mesh::RepairReport& report) {
  const auto& tv = tris.vertices;
  const std::size_t nt = tv.size();
  std::vector<char> flip(nt, 0), visited(nt, 0);
  std::vector<Index> component_faces;
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (tris.removed[seed] != 0 || visited[seed] != 0) continue;
    component_faces.clear();
    component_faces.push_back(static_cast<Index>(seed));
    visited[seed] = 1;
    std::size_t flipped = 0;
    for (std::size_t q = 0; q < component_faces.size(); ++q) {
      const Index t = component_faces[q];
      for (Index k = 0; k < 3; ++k) {
        const Index c = 3 * t + k;
        const Index p = partner[c];
        if (p == kInvalidIndex) continue;
        const Index u = p / 3;
        const char want = static_cast<char>(flip[t] ^ (edge_from(tv, c) == edge_from(tv, p)));
        if (visited[u] == 0) {
          visited[u] = 1;
          flip[u] = want;
          flipped += static_cast<std::size_t>(want);
          component_faces.push_back(u);
        } else if (flip[u] != want) {
          throw InputError(options.source, 0, fmt::format("face {}", tris.source_face[u]),
                           "the surface is non-orientable (a Moebius-like band); rectatlas "
                           "needs an orientable surface");
        }
      }
    }
    if (2 * flipped > component_faces.size()) {
      for (Index t : component_faces) flip[t] = static_cast<char>(flip[t] ^ 1);
      flipped = component_faces.size() - flipped;
    }
    if (flipped > 0) {
      report.faces_flipped += flipped;
      ++report.components_reoriented;
    }
  }
  return flip;
}

void apply_flips(RepairTriangles& tris, const std::vector<char>& flip,
                 const mesh::RepairOptions& options) {
  for (std::size_t t = 0; t < flip.size(); ++t)
    if (flip[t] != 0) {
      if (options.strict)
        throw InputError(options.source, 0, fmt::format("face {}", tris.source_face[t]),
                         "its orientation disagrees with the rest of its component and would be "
                         "flipped (rejected by --strict)");
      std::swap(tris.vertices[t][1], tris.vertices[t][2]);
      std::swap(tris.corners[t][1], tris.corners[t][2]);
    }
}

// Fans: the corners of a vertex joined across each manifold edge. A vertex whose corners form
// several sets is a bow-tie (or sits on a cut non-manifold edge); `split` marks those.
struct Fans {
  UnionFind corners;
  std::vector<char> split;  // per vertex
};

Fans find_fans(const RepairTriangles& tris, const EdgeTable& table, std::size_t num_vertices,
               const mesh::RepairOptions& options, mesh::ValidationReport& found) {
  const auto& tv = tris.vertices;
  const std::size_t nt = tv.size();
  Fans fans{UnionFind(3 * nt), std::vector<char>(num_vertices, 0)};
  std::vector<Index> corner_count(num_vertices, 0), merges(num_vertices, 0);
  for (std::size_t t = 0; t < nt; ++t)
    if (tris.removed[t] == 0)
      for (Index v : tv[t]) ++corner_count[v];
  for (std::size_t e = 0; e < table.num_edges(); ++e) {
    const auto inc = table.edge(e);
    if (inc.size() != 2) continue;
    const Index t0 = inc[0] / 3, t1 = inc[1] / 3;
    for (Index v : {edge_from(tv, inc[0]), edge_to(tv, inc[0])}) {
      // edge_from/edge_to read the flipped triangles: the pair is the same set of two vertices.
      if (fans.corners.unite(3 * t0 + position_of(tv[t0], v), 3 * t1 + position_of(tv[t1], v)))
        ++merges[v];
    }
  }
  for (std::size_t v = 0; v < num_vertices; ++v)
    if (corner_count[v] > 0 && corner_count[v] - merges[v] > 1) {
      ++found.nonmanifold_vertices;
      fans.split[v] = 1;
      if (options.strict)
        throw InputError(options.source, 0, fmt::format("vertex {}", v),
                         "several fans of faces meet only at this vertex (non-manifold; "
                         "rejected by --strict)");
    }
  return fans;
}

// The kept triangles on compacted vertex indices (unreferenced vertices dropped), a split
// vertex getting a copy for each fan after its first.
ManifoldResult build_output(const RepairTriangles& tris, std::size_t num_vertices, Fans& fans,
                            mesh::RepairReport& report) {
  const auto& tv = tris.vertices;
  const std::size_t nt = tv.size();
  ManifoldResult out;
  std::vector<Index> new_index(num_vertices, kInvalidIndex);
  for (std::size_t t = 0; t < nt; ++t)
    if (tris.removed[t] == 0)
      for (Index v : tv[t]) new_index[v] = 0;
  for (std::size_t v = 0; v < num_vertices; ++v) {
    if (new_index[v] == kInvalidIndex) {
      ++report.unreferenced_vertices_removed;
      continue;
    }
    new_index[v] = static_cast<Index>(out.source_vertex.size());
    out.source_vertex.push_back(static_cast<Index>(v));
  }
  std::vector<Index> first_fan(num_vertices, kInvalidIndex);
  std::unordered_map<Index, Index> fan_copy;
  out.triangles.reserve(nt);
  out.corners.reserve(nt);
  out.source_face.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    if (tris.removed[t] != 0) continue;
    std::array<Index, 3> tri{};
    for (Index k = 0; k < 3; ++k) {
      const Index v = tv[t][k];
      tri[k] = new_index[v];
      if (fans.split[v] == 0) continue;
      const Index root = fans.corners.find(static_cast<Index>(3 * t) + k);
      if (first_fan[v] == kInvalidIndex) first_fan[v] = root;
      if (root == first_fan[v]) continue;
      const auto [it, added] = fan_copy.emplace(root, static_cast<Index>(out.source_vertex.size()));
      if (added) {
        out.source_vertex.push_back(v);
        ++report.vertices_added_by_split;
      }
      tri[k] = it->second;
    }
    out.triangles.push_back(tri);
    out.corners.push_back(tris.corners[t]);
    out.source_face.push_back(tris.source_face[t]);
  }
  return out;
}

}  // namespace

ManifoldResult make_manifold(RepairTriangles& tris, std::size_t num_vertices,
                             const mesh::RepairOptions& options, mesh::RepairReport& report) {
  EdgeTable table = build_edge_table(tris.vertices, num_vertices, tris.removed);
  remove_duplicates(tris, table, options, report.input);
  const std::vector<Index> partner = pair_manifold_edges(tris, table, options, report.input);
  apply_flips(tris, orient_components(tris, partner, options, report), options);
  Fans fans = find_fans(tris, table, num_vertices, options, report.input);
  return build_output(tris, num_vertices, fans, report);
}

}  // namespace rectatlas::detail
