#include <rectatlas/chart_embed.h>
#include <rectatlas/error.h>

#include <fmt/format.h>

#include <chrono>
#include <numeric>

#include "chart/clustering_editor.h"
#include "chart/loop_walk.h"
#include "mesh/union_find.h"

namespace rectatlas::chart {
namespace {

using rectatlas::detail::UnionFind;

bool glued(const Mesh& mesh, const cluster::Clustering& c, Edge e) {
  const Halfedge h = mesh.halfedge(e, 0);
  const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
  return f.is_valid() && g.is_valid() && c.face_cluster[f.idx()] == c.face_cluster[g.idx()] &&
         c.edge_seam[e.idx()] == 0;
}

// Corners 3f + k joined across glued edges: one class per vertex of a chart's cut surface.
UnionFind cut_surface_corners(const Mesh& mesh, const cluster::Clustering& c) {
  UnionFind uf(3 * mesh.num_faces());
  for (Edge e : mesh.edges()) {
    if (!glued(mesh, c, e)) continue;
    const Halfedge h = mesh.halfedge(e, 0);
    const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    for (Vertex v : {mesh.from_vertex(h), mesh.to_vertex(h)})
      uf.unite(3 * f.idx() + static_cast<Index>(mesh.corner_index(f, v)),
               3 * g.idx() + static_cast<Index>(mesh.corner_index(g, v)));
  }
  return uf;
}

// The sides of the rectangle a boundary offset lies on (bits 0..3: bottom, right, top, left);
// a corner lies on two.
unsigned sides_of(double offset, std::int64_t w, std::int64_t h) {
  const double p = 2.0 * static_cast<double>(w + h);
  const double c[4] = {0.0, static_cast<double>(w), static_cast<double>(w + h),
                       static_cast<double>(2 * w + h)};
  unsigned bits = 0;
  for (int s = 0; s < 4; ++s) {
    const double a = c[s], b = s == 3 ? p : c[s + 1];
    if (offset >= a - 1e-9 && offset <= b + 1e-9) bits |= 1U << s;
  }
  if (offset <= 1e-9 || offset >= p - 1e-9) bits |= 1U | (1U << 3);
  return bits;
}

}  // namespace

Eigen::Vector2d rectangle_point(double offset, std::int64_t w, std::int64_t h) {
  const double W = static_cast<double>(w), H = static_cast<double>(h);
  if (offset <= W) return {offset, 0.0};
  if (offset <= W + H) return {W, offset - W};
  if (offset <= 2.0 * W + H) return {2.0 * W + H - offset, H};
  return {0.0, 2.0 * (W + H) - offset};
}

RectangleEmbedding embed_charts(Mesh& mesh, cluster::Clustering& clustering, const Borders& borders,
                                const CornerResult& corners, const EmbeddingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!corners.ok) throw UsageError("embed_charts: the corners were not placed: " + corners.reason);
  RectangleEmbedding out;
  const std::size_t charts = borders.loops.size();

  // Boundary offsets per cut-surface corner class, from every chart's loop.
  const auto boundary_offsets = [&](UnionFind& classes) {
    std::vector<double> offset(3 * mesh.num_faces(), -1.0);
    for (Index k = 0; k < charts; ++k)
      for (const detail::Position& x : detail::positions(mesh, borders, k)) {
        const Face f = mesh.face(x.out);
        const Index root =
            classes.find(3 * f.idx() + static_cast<Index>(mesh.corner_index(f, x.vertex)));
        offset[root] = x.offset;
      }
    return offset;
  };

  // §5.3: split crossing edges, whose two ends would land on one side of the rectangle.
  {
    UnionFind classes = cut_surface_corners(mesh, clustering);
    const std::vector<double> offset = boundary_offsets(classes);
    std::vector<Edge> crossing;
    for (Edge e : mesh.edges()) {
      if (!glued(mesh, clustering, e)) continue;
      const Halfedge h = mesh.halfedge(e, 0);
      const Face f = mesh.face(h);
      const Index k = clustering.face_cluster[f.idx()];
      const double oa = offset[classes.find(
          3 * f.idx() + static_cast<Index>(mesh.corner_index(f, mesh.from_vertex(h))))];
      const double ob = offset[classes.find(
          3 * f.idx() + static_cast<Index>(mesh.corner_index(f, mesh.to_vertex(h))))];
      if (oa < 0.0 || ob < 0.0) continue;
      const ChartRectangle& r = corners.charts[k];
      if ((sides_of(oa, r.width, r.height) & sides_of(ob, r.width, r.height)) != 0)
        crossing.push_back(e);
    }
    if (!crossing.empty()) {
      detail::ClusteringEditor editor(mesh, clustering);
      for (Edge e : crossing) editor.split_edge(e, 0.5);
      editor.commit();
    }
    out.crossing_edges_split = crossing.size();
  }

  UnionFind classes = cut_surface_corners(mesh, clustering);
  const std::vector<double> offset = boundary_offsets(classes);
  out.corner_uv.assign(mesh.num_faces(), {});
  std::vector<Index> local(3 * mesh.num_faces(), kInvalidIndex);  // class root → chart vertex
  for (Index k = 0; k < charts; ++k) {
    const ChartRectangle& r = corners.charts[k];
    const auto& faces = clustering.clusters[k].faces;
    std::vector<Eigen::Vector3d> points;
    std::vector<std::array<Index, 3>> tris;
    tris.reserve(faces.size());
    for (Face f : faces) {
      const auto vs = mesh.vertices(f);
      std::array<Index, 3> t{};
      for (Index j = 0; j < 3; ++j) {
        const Index root = classes.find(3 * f.idx() + j);
        if (local[root] == kInvalidIndex) {
          local[root] = static_cast<Index>(points.size());
          points.push_back(mesh.position(vs[j]));
        }
        t[j] = local[root];
      }
      tris.push_back(t);
    }
    Mesh disk;
    try {
      disk = Mesh::from_triangles(points, tris);
    } catch (const InputError& e) {
      throw MethodError(
          fmt::format("chart {}: its cut surface is not a manifold disk ({})", k, e.what()));
    }
    std::vector<Vertex> boundary;
    std::vector<Eigen::Vector2d> boundary_uv;
    for (const detail::Position& x : detail::positions(mesh, borders, k)) {
      const Face f = mesh.face(x.out);
      const Index root =
          classes.find(3 * f.idx() + static_cast<Index>(mesh.corner_index(f, x.vertex)));
      boundary.push_back(Vertex(local[root]));
      boundary_uv.push_back(rectangle_point(offset[root], r.width, r.height));
    }
    EmbeddingResult embedded;
    try {
      embedded = embed_disk(disk, boundary, boundary_uv, options);
    } catch (const Error& e) {
      throw MethodError(fmt::format("chart {}: {}", k, e.what()));
    }
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (int j = 0; j < 3; ++j) out.corner_uv[faces[i].idx()][j] = embedded.uv[tris[i][j]];
    for (Face f : faces)
      for (Index j = 0; j < 3; ++j) local[classes.find(3 * f.idx() + j)] = kInvalidIndex;
  }
  for (Face f : mesh.faces()) {
    const auto& u = out.corner_uv[f.idx()];
    const double a2 = (u[1] - u[0]).x() * (u[2] - u[0]).y() - (u[1] - u[0]).y() * (u[2] - u[0]).x();
    if (!(a2 > 0.0)) {
      ++out.flipped;
    } else if (a2 < 2e-3) {
      ++out.slivers;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace rectatlas::chart
