#pragma once
//! \file quad_mesh.h
//! \brief The quad mesh a multi-chart geometry image encodes (Carr et al. 2006, §7 "Quad
//! Meshes"): every surface sample one vertex, every texel cell of every chart one quad.
//!
//! Rules (docs/pde.md, "Quad meshes"):
//! - A sample shared by several charts (a border, a T-junction, a corner, a fixed vertex) is one
//!   vertex: the mesh is watertight, with no duplicate vertices across charts.
//! - The paper's n-gon: at an interior extraordinary sample V (valence n ≠ 4), the n cells around
//!   V become one face, the polygon through the 2n samples around V (its n neighbours along the
//!   sides and its n diagonal neighbours), and V is dropped (it is the polygon's centre; the
//!   smoothing filter averages it over the same samples). Where V lies on a cell of an n-gon made
//!   before it (in sample order), or its ring is not a simple polygon, V keeps its vertex.
//!   `split_ngons` puts every V back and splits each such polygon into its n quads: a pure quad
//!   mesh, every sample a vertex.
//! - The mesh boundary stays the boundary; stars on it keep their vertex.
//! - With stride s > 1 a chart whose width and height are multiples of s keeps every s-th sample
//!   of each direction; a chart that is not is kept whole. A sample is kept when some chart that
//!   holds it keeps it (and at every chart corner), and a face lists every kept sample along its
//!   sides, so the mesh stays watertight where a coarse cell meets a finer neighbour (such a face
//!   has more than 4 vertices).

#include <rectatlas/mesh/polygon_mesh.h>
#include <rectatlas/pde/chart_grids.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace rectatlas::pde {

struct QuadMeshOptions {
  //! Keep every s-th sample of charts whose sizes allow it, 1 … 1024.
  int stride = 1;
  //! Split the paper's n-gons into the quads around their centre (every sample a vertex), and
  //! split the faces of more than 4 vertices that stride leaves into quads and one triangle.
  bool split_ngons = false;
};

struct QuadMeshResult {
  PolygonMesh mesh;
  //! Per vertex, its surface sample id (TexelTopology).
  std::vector<std::size_t> sample_of_vertex;
  //! Per face, the chart whose texel cell (or coarse cell) it is; kInvalidIndex for the paper's
  //! n-gons, which span several charts.
  std::vector<Index> face_chart;
  //! Per face corner (as mesh.face_vertices), its texel in face_chart's frame: the quad mesh's
  //! texture coordinates (divide by the chart's width and height); {−1, −1} on an n-gon.
  std::vector<std::array<std::int32_t, 2>> corner_texel;
  //! The paper's n-gons made, per valence n: each a polygon of 2n vertices.
  std::map<int, std::size_t> ngons_by_valence;
  //! Interior extraordinary samples that keep their vertex and cells: on a cell of an n-gon
  //! made before (two of them on one cell, e.g. across a chart one texel wide), or whose ring
  //! of samples is pinched (a sample on two cells not next to each other around it).
  std::size_t ngons_skipped = 0;
  //! Faces by their number of vertices.
  std::map<std::size_t, std::size_t> faces_by_size;
  //! The charts whose width or height is not a multiple of the stride, kept whole.
  std::vector<Index> charts_not_strided;
};

//! The quad mesh of the chart grids with these core positions (grids.positions, or a smoothed
//! copy of them: the same layout).
//! \throws UsageError for invalid options or a field of another layout; MethodError at a
//! cell that holds a sample twice (a chart corner whose two sides are glued to each other, a
//! cone of one quadrant, which coarse atlases can have: no polygon mesh has that cell).
QuadMeshResult quad_mesh(const ChartGrids& grids, const ChartField<Eigen::Vector3d>& positions,
                         const QuadMeshOptions& options = {});

}  // namespace rectatlas::pde
