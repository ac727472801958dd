#pragma once
// Border fairing, before §5. A Phase I border follows mesh edges, and where the edges run across
// its direction it zigzags: a border vertex whose chart wedge spans 120° on one side spans 240°
// on the other. §5.3 puts every border vertex of a rectangle side on a straight line, which
// opens the 120° wedge to 180° and stretches the faces along the border (on dragon, the faces
// with an edge on a border held 41% of the excess L2 stretch on 18% of the area). Fairing cuts
// such a convex wedge along the chord between the midpoints of its two border edges and gives
// the piece at the vertex to the chart across, so the border runs through the midpoints: the
// midpoint polygon of a regular zigzag is a straight line. Only new vertices on existing edges
// and new edges inside existing faces are made, so the surface stays the same.

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/mesh/mesh.h>

#include <vector>

namespace rectatlas::chart::detail {

struct FairBordersOptions {
  //! A border vertex is cut when one of its two chart wedges spans less than 180° minus this
  //! (3D angles, degrees).
  double min_turn_degrees = 30.0;
  //! Border edges sharper than this dihedral angle (degrees) are creases and stay.
  double max_dihedral_degrees = 40.0;
};

struct FairBordersResult {
  std::size_t vertices_cut = 0;
  //! Per face of the faired mesh, the face of the input mesh it lies in.
  std::vector<Face> source;
};

// Fairs the borders between pairs of distinct charts at vertices where exactly two charts meet
// (no seam, not on the mesh boundary); fixed vertices stay. Every chart stays a disk, and the
// Phase I flattening of a moved piece is carried into its new chart's frame by the affine map
// that agrees with the new chart at the piece's three corners on its old border.
FairBordersResult fair_borders(Mesh& mesh, cluster::Clustering& clustering,
                               const FairBordersOptions& options = {});

}  // namespace rectatlas::chart::detail
