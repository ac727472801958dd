// Uniform Catmull–Clark refinement written out (Catmull and Clark 1978), with the boundary as a
// crease: OpenSubdiv's topology refinement took 4.3 of the 7.0 s of two levels of a 824K-face
// quad mesh (BENCHMARKS.md, "Quad mesh and Catmull–Clark"), and past the first level every
// face is a quad. Child vertices: the children of the vertices, then of the faces, then of the
// edges.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>

#include <fmt/format.h>

#include <limits>

#include "pde/catmull_clark_refine.h"

namespace rectatlas::pde::detail {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Adjacency {
  std::vector<std::uint32_t> face_of_corner;
  std::vector<std::uint32_t> next_corner;  // the corner after it in its face
  std::vector<std::uint32_t> opposite;     // the corner of the other half of its edge, or kNone
  std::vector<std::uint32_t> edge_of_corner;
  std::vector<std::uint32_t> edge_corner;  // per edge, one of its corners (the boundary one)
  std::vector<std::uint32_t> out_start;    // per vertex, into out_corner
  std::vector<std::uint32_t> out_corner;   // the corners leaving each vertex
};

Adjacency adjacency(const PolygonMesh& m) {
  const std::size_t corners = m.face_vertices.size(), nv = m.num_vertices();
  Adjacency a;
  a.face_of_corner.resize(corners);
  a.next_corner.resize(corners);
  mesh::parallel_for(m.num_faces(), std::size_t{4096}, [&](std::size_t f) {
    const std::uint32_t b = m.face_start[f], e = m.face_start[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      a.face_of_corner[c] = static_cast<std::uint32_t>(f);
      a.next_corner[c] = c + 1 == e ? b : c + 1;
    }
  });
  a.out_start.assign(nv + 1, 0);
  for (const std::uint32_t v : m.face_vertices) ++a.out_start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) a.out_start[v + 1] += a.out_start[v];
  a.out_corner.resize(corners);
  std::vector<std::uint32_t> fill(a.out_start.begin(), a.out_start.end() - 1);
  for (std::uint32_t c = 0; c < corners; ++c) a.out_corner[fill[m.face_vertices[c]]++] = c;
  a.opposite.assign(corners, kNone);
  mesh::parallel_for(corners, std::size_t{16384}, [&](std::size_t c) {
    const std::uint32_t from = m.face_vertices[c], to = m.face_vertices[a.next_corner[c]];
    for (std::uint32_t k = a.out_start[to]; k < a.out_start[to + 1]; ++k) {
      const std::uint32_t o = a.out_corner[k];
      if (m.face_vertices[a.next_corner[o]] == from) {
        a.opposite[c] = o;
        break;
      }
    }
  });
  a.edge_of_corner.resize(corners);
  for (std::uint32_t c = 0; c < corners; ++c) {
    const std::uint32_t o = a.opposite[c];
    if (o != kNone && o < c) {
      a.edge_of_corner[c] = a.edge_of_corner[o];
      continue;
    }
    if (o != kNone && a.opposite[o] != c)
      throw UsageError(
          fmt::format("catmull-clark: the edge at corner {} has more than two faces", c));
    a.edge_of_corner[c] = static_cast<std::uint32_t>(a.edge_corner.size());
    a.edge_corner.push_back(c);
  }
  return a;
}

// One level: positions and quads of the refined mesh.
PolygonMesh refine_once(const PolygonMesh& m) {
  if (4 * m.face_vertices.size() >= kNone || m.num_vertices() + m.face_vertices.size() >= kNone)
    throw UsageError(fmt::format("catmull-clark: {} corners refine past 2^32 - 1 indices",
                                 m.face_vertices.size()));
  const Adjacency a = adjacency(m);
  const std::size_t nv = m.num_vertices(), nf = m.num_faces(), ne = a.edge_corner.size();
  const std::size_t first_face = nv, first_edge = nv + nf;
  PolygonMesh out;
  out.positions.resize(nv + nf + ne);
  std::vector<Eigen::Vector3d>& p = out.positions;
  const std::vector<Eigen::Vector3d>& x = m.positions;
  mesh::parallel_for(nf, std::size_t{4096}, [&](std::size_t f) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const std::uint32_t v : m.face(f)) sum += x[v];
    p[first_face + f] = sum / static_cast<double>(m.face_size(f));
  });
  mesh::parallel_for(ne, std::size_t{4096}, [&](std::size_t e) {
    const std::uint32_t c = a.edge_corner[e], o = a.opposite[c];
    const Eigen::Vector3d mid = x[m.face_vertices[c]] + x[m.face_vertices[a.next_corner[c]]];
    p[first_edge + e] = o == kNone
                            ? Eigen::Vector3d(0.5 * mid)
                            : Eigen::Vector3d(0.25 * (mid + p[first_face + a.face_of_corner[c]] +
                                                      p[first_face + a.face_of_corner[o]]));
  });
  mesh::parallel_for(nv, std::size_t{4096}, [&](std::size_t v) {
    const std::uint32_t b = a.out_start[v], e = a.out_start[v + 1];
    if (b == e) {
      p[v] = x[v];
      return;
    }
    // A boundary vertex follows its boundary curve: (a + 6 x + b) / 8 of its two boundary
    // neighbours. The boundary edge leaving v has no opposite; the one arriving at v is the
    // corner before an outgoing one, also without an opposite.
    std::uint32_t leaving = kNone, arriving = kNone;
    Eigen::Vector3d faces = Eigen::Vector3d::Zero(), edges = Eigen::Vector3d::Zero();
    for (std::uint32_t k = b; k < e; ++k) {
      const std::uint32_t c = a.out_corner[k];
      faces += p[first_face + a.face_of_corner[c]];
      edges += x[m.face_vertices[a.next_corner[c]]];
      if (a.opposite[c] == kNone) leaving = c;
      // The corner before c in its face arrives at v.
      const std::uint32_t f = a.face_of_corner[c];
      const std::uint32_t before = c == m.face_start[f] ? m.face_start[f + 1] - 1 : c - 1;
      if (a.opposite[before] == kNone) arriving = before;
    }
    if (leaving != kNone && arriving != kNone) {
      p[v] =
          (x[m.face_vertices[a.next_corner[leaving]]] + 6.0 * x[v] + x[m.face_vertices[arriving]]) /
          8.0;
      return;
    }
    // Interior: (Q + 2R + (n − 3) S) / n with Q the mean of the face points, R of the edge
    // midpoints, n the valence.
    const auto n = static_cast<double>(e - b);
    const Eigen::Vector3d q = faces / n, r = 0.5 * (x[v] + edges / n);
    p[v] = (q + 2.0 * r + (n - 3.0) * x[v]) / n;
  });
  out.face_start.resize(m.face_vertices.size() + 1);
  out.face_vertices.resize(4 * m.face_vertices.size());
  mesh::parallel_for(nf, std::size_t{4096}, [&](std::size_t f) {
    const std::uint32_t b = m.face_start[f], e = m.face_start[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t before = c == b ? e - 1 : c - 1;
      std::uint32_t* q = out.face_vertices.data() + 4 * static_cast<std::size_t>(c);
      q[0] = m.face_vertices[c];
      q[1] = static_cast<std::uint32_t>(first_edge + a.edge_of_corner[c]);
      q[2] = static_cast<std::uint32_t>(first_face + f);
      q[3] = static_cast<std::uint32_t>(first_edge + a.edge_of_corner[before]);
      out.face_start[c + 1] = 4 * (c + 1);
    }
  });
  return out;
}

}  // namespace

PolygonMesh refine_uniform(const PolygonMesh& mesh, int levels) {
  PolygonMesh m = refine_once(mesh);
  for (int level = 1; level < levels; ++level) m = refine_once(m);
  return m;
}

}  // namespace rectatlas::pde::detail
