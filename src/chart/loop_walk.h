#pragma once
// Walking a chart's boundary loop ℓ: its half-edges in order and the texel offset of each
// boundary vertex along it (whole texels at segment ends, arc-length fractions inside).

#include <rectatlas/chart/borders.h>

#include <vector>

namespace rectatlas::chart::detail {

// The half-edges of a step in the order its chart's loop walks them.
inline std::vector<Halfedge> walk(const Mesh& mesh, const Segment& s, bool reversed) {
  if (!reversed) return s.halfedges;
  std::vector<Halfedge> out;
  out.reserve(s.halfedges.size());
  for (auto it = s.halfedges.rbegin(); it != s.halfedges.rend(); ++it)
    out.push_back(mesh.opposite(*it));
  return out;
}

inline double edge_length(const Mesh& mesh, Halfedge h) {
  return (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).norm();
}

// Where along chart k's loop (step, walked half-edges before the vertex, texel offset from the
// loop start) each boundary vertex sits; offsets inside a segment follow arc length.
struct Position {
  std::size_t step;
  std::size_t j;
  double offset;
  Vertex vertex;
  Halfedge out;  // walked half-edge leaving the vertex
};

inline std::vector<Position> positions(const Mesh& mesh, const Borders& b, Index k) {
  std::vector<Position> out;
  double start = 0.0;
  for (std::size_t i = 0; i < b.loops[k].size(); ++i) {
    const LoopStep& st = b.loops[k][i];
    const Segment& s = b.segments[st.segment];
    const std::vector<Halfedge> hs = walk(mesh, s, st.reversed);
    double arc = 0.0;
    for (std::size_t j = 0; j < hs.size(); ++j) {
      const double f = s.length > 0.0 ? arc / s.length : 0.0;
      out.push_back(
          {i, j, start + f * static_cast<double>(s.texels), mesh.from_vertex(hs[j]), hs[j]});
      arc += edge_length(mesh, hs[j]);
    }
    start += static_cast<double>(s.texels);
  }
  return out;
}

}  // namespace rectatlas::chart::detail
