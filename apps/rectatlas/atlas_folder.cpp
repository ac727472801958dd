// Reading an atlas folder back: atlas.json (atlas_folder_json.h), mesh.obj and its texel
// coordinates (atlas_folder_mesh.h), the borders numbered as atlas.json numbers them
// (atlas_folder_borders.h); then the checks make_atlas() ran when it was written, and the border
// table recomputed from the mesh against the one atlas.json holds.

#include "atlas_folder.h"

#include <rectatlas/chart/border_table.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>

#include "atlas_folder_borders.h"
#include "atlas_folder_json.h"
#include "atlas_folder_mesh.h"

namespace rectatlas::cli {
namespace {

namespace fs = std::filesystem;

bool same_run(const chart::BorderRun& a, const chart::BorderRun& b) {
  if (a.side != b.side || a.begin != b.begin || a.texels != b.texels || a.segment != b.segment ||
      a.neighbour != b.neighbour)
    return false;
  return a.neighbour == kInvalidIndex ||
         (a.neighbour_side == b.neighbour_side && a.neighbour_begin == b.neighbour_begin &&
          a.reversed == b.reversed);
}

// atlas.json's "borders" against chart::border_table() of the charts rebuilt from mesh.obj.
void compare_border_tables(const chart::BorderTable& written, const chart::BorderTable& rebuilt,
                           const std::string& json_file) {
  for (std::size_t k = 0; k < rebuilt.size(); ++k) {
    const std::string where = fmt::format("chart {}", k);
    const auto& w = written[k];
    const auto& r = rebuilt[k];
    for (std::size_t i = 0; i < std::min(w.size(), r.size()); ++i)
      if (!same_run(w[i], r[i]))
        throw InputError(json_file, 0, where,
                         fmt::format("run {} of \"borders\" is {}, but mesh.obj gives {}", i,
                                     describe_run(w[i]), describe_run(r[i])));
    if (w.size() != r.size())
      throw InputError(json_file, 0, where,
                       fmt::format("\"borders\" lists {} runs, but mesh.obj's border has {}",
                                   w.size(), r.size()));
  }
}

void require_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(file.string(), 0, "",
                     "is missing: an atlas folder holds mesh.obj and atlas.json, as 'rectatlas "
                     "atlas IN -o DIR' writes them");
}

}  // namespace

AtlasFolder read_atlas_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), 0, "", "is not a folder");
  const FolderFiles files{(dir / "mesh.obj").string(), (dir / "atlas.json").string()};
  require_file(files.json);
  require_file(files.obj);

  AtlasFolder out;
  const AtlasJson atlas = parse_atlas_json(io::read_file_bytes(files.json), files.json, out.report);
  FolderMesh obj = read_folder_obj(files.obj);
  std::vector<std::array<Eigen::Vector2d, 3>> texels = chart_texels(obj, atlas, files.json);

  chart::ChartSet& cs = out.charts;
  cs.clustering = folder_clustering(obj.mesh, obj.face_chart, texels, atlas);
  FolderBorders borders = rebuild_borders(obj.mesh, cs.clustering, texels, atlas, files);
  cs.mesh = std::move(obj.mesh);
  cs.borders = std::move(borders.borders);
  cs.rectangles = std::move(borders.rectangles);
  cs.corner_uv = std::move(texels);
  cs.clustering.corner_uv.resize(cs.corner_uv.size());
  for (std::size_t f = 0; f < cs.corner_uv.size(); ++f)
    for (std::size_t i = 0; i < 3; ++i)
      cs.clustering.corner_uv[f][i] = cs.corner_uv[f][i] / atlas.gamma;
  cs.gamma = atlas.gamma;
  cs.stats.gamma_choice.gamma = atlas.gamma;
  // Face f of mesh.obj is the face f of the chart set: there is no other input to map back to.
  cs.source_face.reserve(cs.mesh.num_faces());
  for (Face f : cs.mesh.faces()) cs.source_face.push_back(f);

  if (const std::string problem = chart::check_chart_set(cs); !problem.empty())
    throw InputError(files.obj, 0, "",
                     fmt::format("{} (docs/architecture.md, invariants 1-3)", problem));
  compare_border_tables(atlas.borders, chart::border_table(cs), files.json);
  cs.stats.stretch_embedded = cs.stats.stretch_optimized = chart::chart_stretch(cs);

  out.atlas.width = atlas.width;
  out.atlas.height = atlas.height;
  out.atlas.textures = atlas.textures;
  out.atlas.seconds = atlas.pack_seconds;
  for (const JsonChart& c : atlas.charts) out.atlas.charts.push_back(c.placement);
  if (const std::string problem = atlas::check_atlas(cs.rectangles, out.atlas); !problem.empty())
    throw InputError(files.json, 0, "",
                     fmt::format("{} (docs/architecture.md, invariant 4)", problem));

  out.input_vertices = cs.mesh.num_vertices();
  if (atlas.input_vertices) {
    if (*atlas.input_vertices > cs.mesh.num_vertices())
      throw InputError(files.json, 0, "\"input\"",
                       fmt::format("\"vertices\" is {}, but mesh.obj has {} vertices",
                                   *atlas.input_vertices, cs.mesh.num_vertices()));
    out.input_vertices = *atlas.input_vertices;
  }
  return out;
}

}  // namespace rectatlas::cli
