#include <rectatlas/mesh/topology.h>

#include <algorithm>

namespace rectatlas::mesh {

Components connected_components(const Mesh& mesh) {
  Components out;
  out.face_component.assign(mesh.num_faces(), kInvalidIndex);
  out.vertex_component.assign(mesh.num_vertices(), kInvalidIndex);
  std::vector<Face> stack;
  for (Face seed : mesh.faces()) {
    if (out.face_component[seed.idx()] != kInvalidIndex) continue;
    const auto c = static_cast<Index>(out.count++);
    out.face_component[seed.idx()] = c;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Face f = stack.back();
      stack.pop_back();
      for (Halfedge h : mesh.halfedges(f)) {
        out.vertex_component[mesh.to_vertex(h).idx()] = c;
        const Face g = mesh.face(mesh.opposite(h));
        if (g.is_valid() && out.face_component[g.idx()] == kInvalidIndex) {
          out.face_component[g.idx()] = c;
          stack.push_back(g);
        }
      }
    }
  }
  return out;
}

std::vector<std::vector<Halfedge>> boundary_loops(const Mesh& mesh) {
  std::vector<std::vector<Halfedge>> loops;
  std::vector<char> seen(mesh.num_halfedges(), 0);
  for (Halfedge start : mesh.halfedges()) {
    if (!mesh.is_boundary(start) || seen[start.idx()] != 0) continue;
    std::vector<Halfedge> loop;
    Halfedge h = start;
    do {
      seen[h.idx()] = 1;
      loop.push_back(h);
      h = mesh.next(h);
    } while (h != start && seen[h.idx()] == 0);
    loops.push_back(std::move(loop));
  }
  return loops;
}

Topology topology(const Mesh& mesh) {
  const Components comps = connected_components(mesh);
  Topology out;
  out.components.resize(comps.count);
  for (Vertex v : mesh.vertices()) {
    const Index c = comps.vertex_component[v.idx()];
    if (c == kInvalidIndex) {
      ++out.isolated_vertices;
    } else {
      ++out.components[c].vertices;
    }
  }
  for (Face f : mesh.faces()) ++out.components[comps.face_component[f.idx()]].faces;
  for (Edge e : mesh.edges()) {
    Halfedge h = mesh.halfedge(e, 0);
    if (mesh.is_boundary(h)) h = mesh.opposite(h);
    ++out.components[comps.face_component[mesh.face(h).idx()]].edges;
    if (mesh.is_boundary(e)) ++out.boundary_edges;
  }
  for (const auto& loop : boundary_loops(mesh)) {
    const Face f = mesh.face(mesh.opposite(loop.front()));
    ++out.components[comps.face_component[f.idx()]].boundary_loops;
    ++out.boundary_loops;
  }
  for (ComponentTopology& c : out.components) {
    c.euler_characteristic =
        static_cast<long>(c.vertices) - static_cast<long>(c.edges) + static_cast<long>(c.faces);
    c.genus = (2 - c.euler_characteristic - static_cast<long>(c.boundary_loops)) / 2;
    out.genus += c.genus;
  }
  return out;
}

}  // namespace rectatlas::mesh
