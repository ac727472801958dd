#pragma once
// The borders of an atlas folder's charts (chart::Borders, §5.1–5.2) and their rectangles,
// rebuilt from mesh.obj and numbered as atlas.json numbers its segments, so that
// chart::border_table() gives atlas.json's "borders" back.

#include <rectatlas/chart/borders.h>
#include <rectatlas/chart/corners.h>
#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "atlas_folder_json.h"

namespace rectatlas::cli {

//! The two files of a folder, as messages name them.
struct FolderFiles {
  std::string obj;
  std::string json;
};

struct FolderBorders {
  chart::Borders borders;
  std::vector<chart::ChartRectangle> rectangles;
};

//! Segments end where chart::find_borders() ends them (where the chart across changes) and at
//! every chart's four corners, found by their texel coordinates, as Phase II's corner placement
//! splits them; each piece of a chart's border is matched with the run of atlas.json's
//! "borders" at its side and offset, and takes that run's segment number. The texel
//! coordinates of border vertices within texel_tolerance() of a rectangle side, and those of
//! segment ends within it of a whole texel, are snapped there (they were exact when written).
//! \throws InputError naming the file where mesh.obj and atlas.json disagree: a chart that is
//! not a disk, a corner without a vertex, a segment end off the texel grid, a piece of border
//! that "borders" or "segments" lacks or describes otherwise.
FolderBorders rebuild_borders(const Mesh& mesh, const cluster::Clustering& clustering,
                              std::vector<std::array<Eigen::Vector2d, 3>>& texels,
                              const AtlasJson& atlas, const FolderFiles& files);

}  // namespace rectatlas::cli
