#pragma once
// mesh.obj of an atlas folder (write_charts_obj() writes it): the charts' mesh as it was, its
// faces' charts from the `g chart_k` groups, and per face corner the chart's own texel
// coordinates, recovered from the atlas UVs by undoing the placement of atlas.json.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "atlas_folder_json.h"

namespace rectatlas::cli {

struct FolderMesh {
  //! mesh.obj's vertices in its order, its faces in its order with their corners as written.
  Mesh mesh;
  std::vector<Index> face_chart;  //!< per face, k of its `g chart_k`
  //! Per face, vt of vertices(f)[c] (atlas UV over its chart's texture).
  std::vector<std::array<Eigen::Vector2d, 3>> vt;
};

//! Reads mesh.obj. \throws InputError naming `path`: unreadable, a face that is not a triangle
//! or has a corner without vt, a face outside any `g chart_k` group, a mesh that is not a
//! manifold oriented one.
FolderMesh read_folder_obj(const std::string& path);

//! How far a recovered texel coordinate of chart k may be from where it was written: the vt
//! were printed exactly (shortest round trip), so only (X + 0.5) / W and its undoing round.
double texel_tolerance(const AtlasJson& atlas, Index chart);

//! Per face corner, its chart's texel coordinates ((X + 0.5) / W, (Y + 0.5) / H undone, then
//! the chart's placement and quarter turn). \throws InputError naming `json_file` where the
//! charts of atlas.json and the groups of mesh.obj differ in number, a chart's face count or
//! its w × h differs from its faces' UVs.
std::vector<std::array<Eigen::Vector2d, 3>> chart_texels(const FolderMesh& obj,
                                                         const AtlasJson& atlas,
                                                         const std::string& json_file);

//! The clustering of the charts: face → chart, seams where a chart's two faces across an edge
//! have different texel coordinates there. The flattening (corner_uv) is left empty for the
//! caller, and cluster frames, distortions and stats at their defaults: Phase I's are not
//! written.
cluster::Clustering folder_clustering(const Mesh& mesh, const std::vector<Index>& face_chart,
                                      const std::vector<std::array<Eigen::Vector2d, 3>>& texels,
                                      const AtlasJson& atlas);

}  // namespace rectatlas::cli
