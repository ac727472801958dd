#pragma once
//! \file topology.h
//! \brief Connected components, boundary loops, Euler characteristic and genus.

#include <rectatlas/mesh/mesh.h>

#include <cstddef>
#include <vector>

namespace rectatlas::mesh {

//! Connected components over faces (two faces are connected when they share an edge).
struct Components {
  std::size_t count = 0;
  std::vector<Index> face_component;    //!< per face, its component in [0, count)
  std::vector<Index> vertex_component;  //!< per vertex; kInvalidIndex for isolated vertices
};
Components connected_components(const Mesh& mesh);

//! Each boundary loop as its boundary half-edges in order (next() of one is the following one).
std::vector<std::vector<Halfedge>> boundary_loops(const Mesh& mesh);

//! Topology of one connected component: χ = V − E + F, genus g = (2 − χ − B) / 2.
struct ComponentTopology {
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::size_t faces = 0;
  std::size_t boundary_loops = 0;
  long euler_characteristic = 0;
  long genus = 0;
};

struct Topology {
  std::vector<ComponentTopology> components;  //!< ordered by the component's lowest face index
  std::size_t isolated_vertices = 0;
  std::size_t boundary_loops = 0;  //!< over all components
  std::size_t boundary_edges = 0;
  long genus = 0;  //!< sum over components
};
Topology topology(const Mesh& mesh);

}  // namespace rectatlas::mesh
