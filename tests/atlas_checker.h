#pragma once
// An independent checker of DESIGN.md's output contract: it reads DIR/mesh.obj and
// DIR/atlas.json as a user would, with its own small parsers, and checks invariants 1–5 without
// any of the library's data structures.

#include <string>
#include <vector>

namespace rectatlas::test {

struct AtlasCheck {
  std::vector<std::string> violations;  //!< empty when every invariant holds
  std::size_t charts = 0;
  std::size_t faces = 0;
  std::size_t border_edges = 0;  //!< chart-boundary edges matched with their other side
  double stretch_efficiency = 0.0;  //!< recomputed from mesh.obj
  double packing_efficiency = 0.0;  //!< recomputed from atlas.json's rectangles
};

//! Reads DIR/mesh.obj and DIR/atlas.json and checks the invariants.
AtlasCheck check_atlas_output(const std::string& dir);

}  // namespace rectatlas::test
