#pragma once
// An independent checker of the output contract (docs/architecture.md): it reads DIR/mesh.obj and
// DIR/atlas.json as a user would, with its own small parsers, and checks invariants 1–5 without
// any of the library's data structures.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace rectatlas::test {

//! A face corner of an OBJ file: 0-based position and texture indices.
struct Corner {
  long v = 0, t = 0;
  bool operator<(const Corner& o) const { return v != o.v ? v < o.v : t < o.t; }
  bool operator==(const Corner& o) const { return v == o.v && t == o.t; }
};

//! An OBJ file as written by `rectatlas atlas`: positions, UVs, triangles and their chart group.
struct Obj {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<double, 2>> vt;
  std::vector<std::array<Corner, 3>> f;
  std::vector<long> chart;  // per face
  std::vector<std::string> problems;
};

//! Reads an OBJ with `g chart_k` groups and `f v/vt` triangles; what does not fit goes to
//! `problems`.
Obj read_obj(const std::string& path);

struct AtlasCheck {
  std::vector<std::string> violations;  //!< empty when every invariant holds
  std::size_t charts = 0;
  std::size_t faces = 0;
  std::size_t border_edges = 0;     //!< chart-boundary edges matched with their other side
  double stretch_efficiency = 0.0;  //!< recomputed from mesh.obj
  double packing_efficiency = 0.0;  //!< recomputed from atlas.json's rectangles
};

//! Reads DIR/mesh.obj and DIR/atlas.json and checks the invariants.
AtlasCheck check_atlas_output(const std::string& dir);

}  // namespace rectatlas::test
