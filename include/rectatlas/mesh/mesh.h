#pragma once
//! \file mesh.h
//! \brief Index-based half-edge triangle mesh with typed handles and typed attribute arrays.
//!
//! Conventions (as pmp-library): the two half-edges of edge e are 2e and 2e+1, so
//! opposite(h) = h ^ 1; a boundary half-edge has no face; a boundary vertex's halfedge(v) is its
//! outgoing boundary half-edge, so circulation starts on the boundary. Every vertex is manifold
//! (one fan of faces) and every edge has one or two faces: mesh::repair() guarantees it for
//! arbitrary files, Mesh::from_triangles() checks it.

#include <rectatlas/mesh/attribute.h>
#include <rectatlas/mesh/handle.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace rectatlas {

class Mesh {
 public:
  Mesh() = default;
  //! Copies connectivity and positions; attributes registered on `other` are not copied.
  Mesh(const Mesh& other);
  Mesh& operator=(const Mesh& other);
  Mesh(Mesh&&) noexcept = default;
  Mesh& operator=(Mesh&&) noexcept = default;
  ~Mesh() = default;

  //! Builds a mesh from consistently oriented triangles that form a manifold. Face t is
  //! triangles[t] and vertices(Face(t)) lists its vertices in the given order.
  //! \throws InputError naming the triangle, when an index is out of range, a triangle repeats a
  //! vertex, an edge has more than two triangles or two with the same direction, or a vertex has
  //! more than one fan. Use mesh::repair() for arbitrary input.
  static Mesh from_triangles(std::vector<Eigen::Vector3d> positions,
                             std::span<const std::array<Index, 3>> triangles);

  // -- sizes ---------------------------------------------------------------------------------
  std::size_t num_vertices() const { return vertex_halfedge_.size(); }
  std::size_t num_halfedges() const { return halfedge_to_.size(); }
  std::size_t num_edges() const { return halfedge_to_.size() / 2; }
  std::size_t num_faces() const { return face_halfedge_.size(); }
  bool empty() const { return face_halfedge_.empty(); }

  // -- element ranges ------------------------------------------------------------------------
  HandleRange<Vertex> vertices() const { return HandleRange<Vertex>(num_vertices()); }
  HandleRange<Halfedge> halfedges() const { return HandleRange<Halfedge>(num_halfedges()); }
  HandleRange<Edge> edges() const { return HandleRange<Edge>(num_edges()); }
  HandleRange<Face> faces() const { return HandleRange<Face>(num_faces()); }

  // -- connectivity --------------------------------------------------------------------------
  Halfedge halfedge(Vertex v) const { return Halfedge(vertex_halfedge_[v.idx()]); }
  Halfedge halfedge(Face f) const { return Halfedge(face_halfedge_[f.idx()]); }
  //! Half-edge i (0 or 1) of edge e.
  Halfedge halfedge(Edge e, int i) const { return Halfedge(2 * e.idx() + static_cast<Index>(i)); }
  Halfedge next(Halfedge h) const { return Halfedge(halfedge_next_[h.idx()]); }
  Halfedge prev(Halfedge h) const { return Halfedge(halfedge_prev_[h.idx()]); }
  Halfedge opposite(Halfedge h) const { return Halfedge(h.idx() ^ 1U); }
  Vertex to_vertex(Halfedge h) const { return Vertex(halfedge_to_[h.idx()]); }
  Vertex from_vertex(Halfedge h) const { return to_vertex(opposite(h)); }
  //! Invalid for a boundary half-edge.
  Face face(Halfedge h) const { return Face(halfedge_face_[h.idx()]); }
  Edge edge(Halfedge h) const { return Edge(h.idx() >> 1U); }
  //! Next outgoing half-edge counter-clockwise around from_vertex(h).
  Halfedge ccw_rotated(Halfedge h) const { return opposite(prev(h)); }
  //! Next outgoing half-edge clockwise around from_vertex(h).
  Halfedge cw_rotated(Halfedge h) const { return next(opposite(h)); }

  bool is_boundary(Halfedge h) const { return !face(h).is_valid(); }
  bool is_boundary(Edge e) const {
    return is_boundary(halfedge(e, 0)) || is_boundary(halfedge(e, 1));
  }
  bool is_boundary(Vertex v) const {
    const Halfedge h = halfedge(v);
    return !h.is_valid() || is_boundary(h);
  }
  //! A vertex with no face.
  bool is_isolated(Vertex v) const { return !halfedge(v).is_valid(); }

  std::array<Halfedge, 3> halfedges(Face f) const {
    const Halfedge h = halfedge(f);
    return {h, next(h), prev(h)};
  }
  std::array<Vertex, 3> vertices(Face f) const {
    const Halfedge h = halfedge(f);
    return {to_vertex(prev(h)), to_vertex(h), to_vertex(next(h))};
  }
  //! The index of v in vertices(f) (0, 1 or 2), or -1 when v is not a vertex of f.
  int corner_index(Face f, Vertex v) const {
    const auto vs = vertices(f);
    return vs[0] == v ? 0 : vs[1] == v ? 1 : vs[2] == v ? 2 : -1;
  }
  //! Outgoing half-edges of v, counter-clockwise, starting at halfedge(v). Calls fn(Halfedge).
  template <class Fn>
  void for_each_outgoing(Vertex v, Fn&& fn) const {
    const Halfedge start = halfedge(v);
    if (!start.is_valid()) return;
    Halfedge h = start;
    do {
      fn(h);
      h = ccw_rotated(h);
    } while (h != start);
  }
  std::size_t valence(Vertex v) const;
  //! The half-edge from a to b, or an invalid handle.
  Halfedge find_halfedge(Vertex a, Vertex b) const;

  // -- geometry ------------------------------------------------------------------------------
  const Eigen::Vector3d& position(Vertex v) const { return positions_[v.idx()]; }
  Eigen::Vector3d& position(Vertex v) { return positions_[v.idx()]; }
  const std::vector<Eigen::Vector3d>& positions() const { return positions_; }

  // -- attributes ----------------------------------------------------------------------------
  //! Registers a typed array that lives as long as the returned handle (or a copy of it) does and
  //! that the mesh keeps in step with its elements: when an operation adds an element, the value
  //! is interpolated (arithmetic and Eigen types) or copied from the element it came from.
  template <class T>
  VertexAttribute<T> add_vertex_attribute(T default_value = T()) {
    return add_attribute<Vertex, T>(vertex_attributes_, num_vertices(), std::move(default_value));
  }
  template <class T>
  HalfedgeAttribute<T> add_halfedge_attribute(T default_value = T()) {
    return add_attribute<Halfedge, T>(halfedge_attributes_, num_halfedges(),
                                      std::move(default_value));
  }
  template <class T>
  EdgeAttribute<T> add_edge_attribute(T default_value = T()) {
    return add_attribute<Edge, T>(edge_attributes_, num_edges(), std::move(default_value));
  }
  template <class T>
  FaceAttribute<T> add_face_attribute(T default_value = T()) {
    return add_attribute<Face, T>(face_attributes_, num_faces(), std::move(default_value));
  }

  // -- modification (the surface stays the same) ----------------------------------------------
  //! Inserts a vertex on edge e at from + t (to - from), with from/to the ends of halfedge(e, 0),
  //! 0 < t < 1, and splits the one or two adjacent triangles. Vertex attributes are interpolated
  //! with weights (1-t, t); half-edge attributes are read as corner values (of to_vertex(h) in
  //! face(h)) and interpolated the same way at the new corners; face attributes of new faces are
  //! copied from the face they split; the two halves of e keep e's edge attribute, the edges
  //! that cut the faces get the default. Afterwards halfedge(e, 0) runs from its old start to the
  //! new vertex.
  //! \throws UsageError when t is not in (0, 1) or e is out of range.
  Vertex split_edge(Edge e, double t);
  //! Inserts a vertex inside face f at the barycentric point (b0, b1, b2) of vertices(f)
  //! (each > 0, summing to 1) and splits f into three; attributes as in split_edge().
  Vertex split_face(Face f, const Eigen::Vector3d& barycentric);

  //! Replaces interior edge e = (a, b) of the triangles (a, b, c) and (b, a, d) by (c, d): the
  //! faces become (d, c, a) and (c, d, b), keeping their indices and face attributes; e keeps its
  //! edge attribute; half-edge attributes keep their corners, the new corners at c and d taking
  //! the values those vertices had across e. The surface stays the same only when the two
  //! triangles are coplanar and form a convex quadrilateral: the caller checks that. Returns false
  //! and changes nothing when e is on the boundary or the edge (c, d) exists already.
  //! \throws UsageError when e is out of range.
  bool flip_edge(Edge e);

  //! Checks the half-edge invariants (next/prev/opposite consistency, face loops of length 3,
  //! boundary vertices pointing at boundary half-edges, manifold fans). Returns an empty string
  //! when they hold, else a description of the first violation. O(#halfedges).
  std::string check_invariants() const;

  //! Bytes held by connectivity and positions (attributes excluded).
  std::size_t memory_bytes() const;

 private:
  template <class H, class T>
  Attribute<H, T> add_attribute(std::vector<std::weak_ptr<detail::AttributeStorageBase>>& list,
                                std::size_t n, T default_value) {
    auto storage = std::make_shared<detail::AttributeStorage<T>>(n, std::move(default_value));
    list.push_back(storage);
    return Attribute<H, T>(std::move(storage));
  }

  using AttributeList = std::vector<std::weak_ptr<detail::AttributeStorageBase>>;
  //! Visits the live attributes of a list and drops the expired ones.
  template <class Fn>
  static void for_each_live(AttributeList& list, Fn&& fn);

  Vertex new_vertex(const Eigen::Vector3d& p);
  Halfedge new_edge(Vertex from, Vertex to);
  Face new_face();
  void link_triangle(Face f, Halfedge a, Halfedge b, Halfedge c);

  std::vector<Eigen::Vector3d> positions_;
  std::vector<Index> vertex_halfedge_;
  std::vector<Index> halfedge_to_;
  std::vector<Index> halfedge_next_;
  std::vector<Index> halfedge_prev_;
  std::vector<Index> halfedge_face_;
  std::vector<Index> face_halfedge_;

  AttributeList vertex_attributes_;
  AttributeList halfedge_attributes_;
  AttributeList edge_attributes_;
  AttributeList face_attributes_;
};

}  // namespace rectatlas
