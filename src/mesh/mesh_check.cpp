#include <rectatlas/mesh/mesh.h>

#include <fmt/format.h>

namespace rectatlas {

std::string Mesh::check_invariants() const {
  const std::size_t nh = num_halfedges();
  if (halfedge_next_.size() != nh || halfedge_prev_.size() != nh || halfedge_face_.size() != nh ||
      nh % 2 != 0 || positions_.size() != num_vertices())
    return "connectivity arrays have inconsistent sizes";
  const auto valid = [](Index i, std::size_t n) { return i < n; };
  for (Halfedge h : halfedges()) {
    const Index i = h.idx();
    if (!valid(halfedge_to_[i], num_vertices()) || !valid(halfedge_next_[i], nh) ||
        !valid(halfedge_prev_[i], nh))
      return fmt::format("halfedge {} has an index out of range", i);
    if (prev(next(h)) != h || next(prev(h)) != h)
      return fmt::format("halfedge {}: next and prev disagree", i);
    if (from_vertex(next(h)) != to_vertex(h))
      return fmt::format("halfedge {}: next does not start where it ends", i);
    if (to_vertex(h) == from_vertex(h)) return fmt::format("halfedge {} is a loop", i);
    if (face(next(h)) != face(h)) return fmt::format("halfedge {}: next is in another face", i);
    if (is_boundary(h) && is_boundary(opposite(h)))
      return fmt::format("edge {} has no face", edge(h).idx());
  }
  for (Face f : faces()) {
    const Halfedge h = halfedge(f);
    if (!valid(h.idx(), nh) || face(h) != f)
      return fmt::format("face {}: its halfedge is not in it", f.idx());
    if (next(next(next(h))) != h) return fmt::format("face {} is not a triangle", f.idx());
  }
  std::vector<Index> outgoing(num_vertices(), 0);
  std::vector<char> boundary_out(num_vertices(), 0);
  for (Halfedge h : halfedges()) {
    ++outgoing[from_vertex(h).idx()];
    if (is_boundary(h)) {
      if (boundary_out[from_vertex(h).idx()] != 0)
        return fmt::format("vertex {} has two outgoing boundary halfedges", from_vertex(h).idx());
      boundary_out[from_vertex(h).idx()] = 1;
    }
  }
  for (Vertex v : vertices()) {
    const Halfedge h = halfedge(v);
    if (!h.is_valid()) {
      if (outgoing[v.idx()] != 0) return fmt::format("vertex {} lost its halfedge", v.idx());
      continue;
    }
    if (!valid(h.idx(), nh) || from_vertex(h) != v)
      return fmt::format("vertex {}: its halfedge does not start there", v.idx());
    if (boundary_out[v.idx()] != 0 && !is_boundary(h))
      return fmt::format("boundary vertex {} does not point at its boundary halfedge", v.idx());
    if (valence(v) != outgoing[v.idx()])
      return fmt::format("vertex {} has more than one fan", v.idx());
  }
  return {};
}

}  // namespace rectatlas
