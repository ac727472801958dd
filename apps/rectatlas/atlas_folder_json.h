#pragma once
// atlas.json of an atlas folder (atlas_report.cpp writes it; docs/atlas.md describes it) read
// into plain values: what the reader needs to rebuild the charts and to check them against
// mesh.obj. Only the keys used are required; metrics, options and timings are left as they are.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/border_table.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rectatlas::cli {

//! One entry of "charts": its rectangle and where the packer put it.
struct JsonChart {
  atlas::Placement placement;
  std::int64_t width = 0;   //!< "w", texels
  std::int64_t height = 0;  //!< "h", texels
  std::size_t faces = 0;
};

//! One entry of "segments" (chart::Segment without its half-edges).
struct JsonSegment {
  Index chart = kInvalidIndex;
  Index other_chart = kInvalidIndex;  //!< null: the mesh boundary
  std::int64_t texels = 0;
  std::size_t edges = 0;
};

struct AtlasJson {
  std::int64_t width = 0;
  std::int64_t height = 0;
  double gamma = 0.0;
  std::vector<JsonChart> charts;
  std::vector<atlas::TextureSize> textures;
  std::vector<JsonSegment> segments;
  chart::BorderTable borders;  //!< "borders", per chart
  //! "input"."vertices": the vertices of the mesh the atlas was made of, when recorded.
  std::optional<std::size_t> input_vertices;
  double pack_seconds = 0.0;  //!< "seconds"."pack" when recorded
};

//! Reads the text of atlas.json. \throws InputError naming `file` and what is wrong: not JSON,
//! not format "rectatlas-atlas" version 1, a key missing or of the wrong type, an index out of
//! range (a chart's texture, a segment's charts, a run's segment or neighbour).
AtlasJson parse_atlas_json(const std::string& text, const std::string& file, nlohmann::json& raw);

//! "bottom 4..10 (segment 7) against chart 2 right 0..6 reversed", for messages.
std::string describe_run(const chart::BorderRun& run);

}  // namespace rectatlas::cli
