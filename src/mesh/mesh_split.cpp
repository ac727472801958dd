// Element creation, the two splits that insert vertices without changing the surface, and the
// edge flip.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/mesh.h>

#include <fmt/format.h>

namespace rectatlas {

template <class Fn>
void Mesh::for_each_live(AttributeList& list, Fn&& fn) {
  std::erase_if(list, [](const auto& weak) { return weak.expired(); });
  for (const auto& weak : list)
    if (auto storage = weak.lock()) fn(*storage);
}

Vertex Mesh::new_vertex(const Eigen::Vector3d& p) {
  positions_.push_back(p);
  vertex_halfedge_.push_back(kInvalidIndex);
  for_each_live(vertex_attributes_, [&](auto& a) { a.resize(num_vertices()); });
  return Vertex(static_cast<Index>(num_vertices() - 1));
}

Halfedge Mesh::new_edge(Vertex from, Vertex to) {
  halfedge_to_.push_back(to.idx());
  halfedge_to_.push_back(from.idx());
  for (int i = 0; i < 2; ++i) {
    halfedge_next_.push_back(kInvalidIndex);
    halfedge_prev_.push_back(kInvalidIndex);
    halfedge_face_.push_back(kInvalidIndex);
  }
  for_each_live(halfedge_attributes_, [&](auto& a) { a.resize(num_halfedges()); });
  for_each_live(edge_attributes_, [&](auto& a) { a.resize(num_edges()); });
  return Halfedge(static_cast<Index>(num_halfedges() - 2));
}

Face Mesh::new_face() {
  face_halfedge_.push_back(kInvalidIndex);
  for_each_live(face_attributes_, [&](auto& a) { a.resize(num_faces()); });
  return Face(static_cast<Index>(num_faces() - 1));
}

void Mesh::link_triangle(Face f, Halfedge a, Halfedge b, Halfedge c) {
  const Halfedge loop[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    halfedge_next_[loop[k].idx()] = loop[(k + 1) % 3].idx();
    halfedge_prev_[loop[k].idx()] = loop[(k + 2) % 3].idx();
    halfedge_face_[loop[k].idx()] = f.idx();
  }
  face_halfedge_[f.idx()] = a.idx();
}

Vertex Mesh::split_edge(Edge e, double t) {
  if (!(t > 0.0 && t < 1.0) || e.idx() >= num_edges())
    throw UsageError(
        fmt::format("split_edge: edge {} and t = {} are not a valid split (need an "
                    "existing edge and 0 < t < 1)",
                    e.idx(), t));
  const Halfedge h = halfedge(e, 0);  // a → b, becomes a → m
  const Halfedge o = opposite(h);     // b → a, becomes m → a
  const Vertex a = from_vertex(h);
  const Vertex b = to_vertex(h);
  const Face f = face(h);
  const Face g = face(o);
  const Halfedge h_next = next(h), h_prev = prev(h), o_next = next(o), o_prev = prev(o);

  const Vertex m = new_vertex((1.0 - t) * position(a) + t * position(b));
  const Index ab[2] = {a.idx(), b.idx()};
  const double w[2] = {1.0 - t, t};
  for_each_live(vertex_attributes_, [&](auto& attr) { attr.interpolate(m.idx(), ab, w); });

  const Halfedge h2 = new_edge(m, b);  // m → b
  const Halfedge o2 = opposite(h2);    // b → m
  for_each_live(edge_attributes_, [&](auto& attr) {
    const Index src[1] = {e.idx()};
    const double one[1] = {1.0};
    attr.interpolate(edge(h2).idx(), src, one);
  });
  halfedge_to_[h.idx()] = m.idx();
  if (vertex_halfedge_[b.idx()] == o.idx()) vertex_halfedge_[b.idx()] = o2.idx();

  const auto copy_corner = [&](Halfedge dst, Halfedge src) {
    const Index s[1] = {src.idx()};
    const double one[1] = {1.0};
    for_each_live(halfedge_attributes_, [&](auto& attr) { attr.interpolate(dst.idx(), s, one); });
  };
  const auto lerp_corner = [&](Halfedge dst, Halfedge at_a, Halfedge at_b) {
    const Index s[2] = {at_a.idx(), at_b.idx()};
    for_each_live(halfedge_attributes_, [&](auto& attr) { attr.interpolate(dst.idx(), s, w); });
  };

  if (f.is_valid()) {
    // f = (a, b, c) becomes (a, m, c) and the new (m, b, c).
    const Vertex c = to_vertex(h_next);
    const Halfedge x = new_edge(m, c);  // m → c
    const Halfedge xo = opposite(x);    // c → m
    copy_corner(h2, h);                 // corner b
    copy_corner(x, h_next);             // corner c
    lerp_corner(xo, h_prev, h);         // corner m
    copy_corner(h, xo);
    link_triangle(f, h, x, h_prev);
    const Face f2 = new_face();
    const Index src[1] = {f.idx()};
    const double one[1] = {1.0};
    for_each_live(face_attributes_, [&](auto& attr) { attr.interpolate(f2.idx(), src, one); });
    link_triangle(f2, h2, h_next, xo);
    face_halfedge_[f.idx()] = h.idx();
  } else {
    copy_corner(h2, h);
    halfedge_next_[h.idx()] = h2.idx();
    halfedge_prev_[h2.idx()] = h.idx();
    halfedge_next_[h2.idx()] = h_next.idx();
    halfedge_prev_[h_next.idx()] = h2.idx();
  }

  if (g.is_valid()) {
    // g = (b, a, d) becomes (m, a, d) and the new (b, m, d).
    const Vertex d = to_vertex(o_next);
    const Halfedge y = new_edge(m, d);  // m → d
    const Halfedge yo = opposite(y);    // d → m
    lerp_corner(yo, o, o_prev);         // corner m, from the corners of a and b
    copy_corner(o2, yo);
    copy_corner(y, o_next);  // corner d
    link_triangle(g, o, o_next, yo);
    const Face g2 = new_face();
    const Index src[1] = {g.idx()};
    const double one[1] = {1.0};
    for_each_live(face_attributes_, [&](auto& attr) { attr.interpolate(g2.idx(), src, one); });
    link_triangle(g2, o2, y, o_prev);
  } else {
    halfedge_next_[o_prev.idx()] = o2.idx();
    halfedge_prev_[o2.idx()] = o_prev.idx();
    halfedge_next_[o2.idx()] = o.idx();
    halfedge_prev_[o.idx()] = o2.idx();
  }

  // Boundary convention: a boundary vertex points at its outgoing boundary half-edge.
  vertex_halfedge_[m.idx()] = !f.is_valid() ? h2.idx() : !g.is_valid() ? o.idx() : h2.idx();
  return m;
}

Vertex Mesh::split_face(Face f, const Eigen::Vector3d& barycentric) {
  if (f.idx() >= num_faces() || !(barycentric.minCoeff() > 0.0) ||
      std::abs(barycentric.sum() - 1.0) > 1e-9)
    throw UsageError(
        fmt::format("split_face: face {} and barycentric ({}, {}, {}) are not a valid "
                    "split (need an existing face, weights > 0 summing to 1)",
                    f.idx(), barycentric[0], barycentric[1], barycentric[2]));
  const auto [h0, h1, h2] = halfedges(f);  // u0 → u1, u1 → u2, u2 → u0
  const auto u = vertices(f);
  const Vertex m = new_vertex(barycentric[0] * position(u[0]) + barycentric[1] * position(u[1]) +
                              barycentric[2] * position(u[2]));
  const Index us[3] = {u[0].idx(), u[1].idx(), u[2].idx()};
  const double w[3] = {barycentric[0], barycentric[1], barycentric[2]};
  for_each_live(vertex_attributes_, [&](auto& attr) { attr.interpolate(m.idx(), us, w); });

  const Halfedge s0 = new_edge(m, u[0]);  // m → u0
  const Halfedge s1 = new_edge(m, u[1]);  // m → u1
  const Halfedge s2 = new_edge(m, u[2]);  // m → u2
  // Corner values: h2 holds u0's, h0 holds u1's, h1 holds u2's.
  const Index corners[3] = {h2.idx(), h0.idx(), h1.idx()};
  const auto set_corner = [&](Halfedge dst, std::span<const Index> src,
                              std::span<const double> wt) {
    for_each_live(halfedge_attributes_, [&](auto& attr) { attr.interpolate(dst.idx(), src, wt); });
  };
  const double one[1] = {1.0};
  set_corner(opposite(s1), corners, w);  // u1 → m in (u0, u1, m)
  set_corner(opposite(s2), corners, w);  // u2 → m in (u1, u2, m)
  set_corner(opposite(s0), corners, w);  // u0 → m in (u2, u0, m)
  set_corner(s0, std::span<const Index>(&corners[0], 1), one);
  set_corner(s1, std::span<const Index>(&corners[1], 1), one);
  set_corner(s2, std::span<const Index>(&corners[2], 1), one);

  const Face f1 = new_face();
  const Face f2 = new_face();
  const Index src[1] = {f.idx()};
  for_each_live(face_attributes_, [&](auto& attr) {
    attr.interpolate(f1.idx(), src, one);
    attr.interpolate(f2.idx(), src, one);
  });
  link_triangle(f, h0, opposite(s1), s0);
  link_triangle(f1, h1, opposite(s2), s1);
  link_triangle(f2, h2, opposite(s0), s2);
  vertex_halfedge_[m.idx()] = s0.idx();
  return m;
}

bool Mesh::flip_edge(Edge e) {
  if (e.idx() >= num_edges())
    throw UsageError(
        fmt::format("flip_edge: edge {} does not exist ({} edges)", e.idx(), num_edges()));
  const Halfedge h0 = halfedge(e, 0);  // a → b in f0 = (a, b, c), becomes d → c
  const Halfedge h1 = halfedge(e, 1);  // b → a in f1 = (b, a, d), becomes c → d
  if (is_boundary(h0) || is_boundary(h1)) return false;
  const Halfedge n0 = next(h0), p0 = prev(h0), n1 = next(h1), p1 = prev(h1);
  const Vertex a = to_vertex(h1), b = to_vertex(h0), c = to_vertex(n0), d = to_vertex(n1);
  if (c == d || find_halfedge(c, d).is_valid()) return false;
  // The new corners at c in f0 and at d in f1 take the values c and d had across the edge.
  const auto copy_corner = [&](Halfedge dst, Halfedge src) {
    const Index s[1] = {src.idx()};
    const double one[1] = {1.0};
    for_each_live(halfedge_attributes_, [&](auto& attr) { attr.interpolate(dst.idx(), s, one); });
  };
  copy_corner(h0, n0);
  copy_corner(h1, n1);
  const Face f0 = face(h0), f1 = face(h1);
  halfedge_to_[h0.idx()] = c.idx();
  halfedge_to_[h1.idx()] = d.idx();
  link_triangle(f0, h0, p0, n1);  // d → c, c → a, a → d
  link_triangle(f1, h1, p1, n0);  // c → d, d → b, b → c
  if (vertex_halfedge_[a.idx()] == h0.idx()) vertex_halfedge_[a.idx()] = n1.idx();
  if (vertex_halfedge_[b.idx()] == h1.idx()) vertex_halfedge_[b.idx()] = n0.idx();
  return true;
}

}  // namespace rectatlas
