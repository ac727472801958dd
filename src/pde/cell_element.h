#pragma once
// One texel cell's linear elements (operators.cpp): the cell matrix that K sums, which the fluid
// solver also needs cell by cell (its velocity is a per-cell covector whose inner product is
// this matrix).

#include <Eigen/Core>

namespace rectatlas::pde::detail {

//! Stiffness and lumped mass of one cell over its corners 00, 10, 01, 11.
struct CellElement {
  double k[4][4] = {};
  double mass[4] = {};
  bool degenerate = false;
};

//! The cell with these corner positions, as surface_operators() assembles it.
CellElement cell_element(const Eigen::Vector3d& x00, const Eigen::Vector3d& x10,
                         const Eigen::Vector3d& x01, const Eigen::Vector3d& x11);

}  // namespace rectatlas::pde::detail
