#include "atlas_folder_mesh.h"

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace rectatlas::cli {
namespace {

// k of a group named chart_k; -1 for any other name.
long chart_of_group(const std::string& name) {
  constexpr std::string_view kPrefix = "chart_";
  if (name.size() <= kPrefix.size() || name.compare(0, kPrefix.size(), kPrefix) != 0) return -1;
  long k = -1;
  const char* end = name.data() + name.size();
  const auto [p, ec] = std::from_chars(name.data() + kPrefix.size(), end, k);
  return ec == std::errc() && p == end && k >= 0 ? k : -1;
}

}  // namespace

FolderMesh read_folder_obj(const std::string& path) {
  // Parsed as a soup and built as it is: a repair could weld, split or reorder, and mesh.obj's
  // vertex order is the contract (the input's vertices first, in the input's order).
  const PolygonSoup soup = io::parse_obj(io::read_file_bytes(path), path);
  const std::size_t n = soup.num_faces();
  if (n == 0) throw InputError(path, 0, "", "has no faces");
  if (soup.face_groups.empty())
    throw InputError(path, 0, "", "has no g chart_k groups (not written by 'rectatlas atlas')");
  if (soup.face_texcoords.empty())
    throw InputError(path, 0, "", "has no vt (not written by 'rectatlas atlas')");
  std::vector<long> group_chart(soup.group_names.size());
  for (std::size_t g = 0; g < group_chart.size(); ++g)
    group_chart[g] = chart_of_group(soup.group_names[g]);

  FolderMesh out;
  out.face_chart.resize(n);
  out.vt.resize(n);
  std::vector<std::array<Index, 3>> triangles(n);
  for (std::size_t f = 0; f < n; ++f) {
    const std::string face = fmt::format("face {}", f + 1);
    if (soup.face_size(f) != 3)
      throw InputError(
          path, 0, face,
          fmt::format("has {} corners; an atlas's mesh.obj has triangles only", soup.face_size(f)));
    const long k = group_chart[soup.face_groups[f]];
    if (k < 0)
      throw InputError(path, 0, face,
                       fmt::format("is in group \"{}\", not in a g chart_k",
                                   soup.group_names[soup.face_groups[f]]));
    out.face_chart[f] = static_cast<Index>(k);
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t corner = soup.face_start[f] + c;
      triangles[f][c] = soup.face_vertices[corner];
      const std::uint32_t t = soup.face_texcoords[corner];
      if (t == kNoIndex) throw InputError(path, 0, face, "has a corner without vt");
      out.vt[f][c] = soup.texcoords[t];
    }
  }
  try {
    out.mesh = Mesh::from_triangles(soup.positions, triangles);
  } catch (const InputError& e) {
    throw InputError(path, 0, e.element(), e.reason());
  }
  return out;
}

double texel_tolerance(const AtlasJson& atlas, Index chart) {
  const atlas::TextureSize& t = atlas.textures[atlas.charts[chart].placement.texture];
  return 1e-9 * static_cast<double>(std::max<std::int64_t>({t.width, t.height, 1}));
}

std::vector<std::array<Eigen::Vector2d, 3>> chart_texels(const FolderMesh& obj,
                                                         const AtlasJson& atlas,
                                                         const std::string& json_file) {
  const std::size_t n = atlas.charts.size();
  std::vector<std::size_t> faces(n, 0);
  for (const Index k : obj.face_chart) {
    if (k >= n)
      throw InputError(
          json_file, 0, "",
          fmt::format("\"charts\" lists {} charts, but mesh.obj has faces in g chart_{}", n, k));
    ++faces[k];
  }
  for (std::size_t k = 0; k < n; ++k)
    if (faces[k] == 0)
      throw InputError(
          json_file, 0, "",
          fmt::format("\"charts\" lists {} charts, but mesh.obj has no g chart_{}", n, k));
  for (std::size_t k = 0; k < n; ++k) {
    if (faces[k] != atlas.charts[k].faces)
      throw InputError(json_file, 0, fmt::format("chart {}", k),
                       fmt::format("\"faces\" is {} but mesh.obj's g chart_{} has {} faces",
                                   atlas.charts[k].faces, k, faces[k]));
  }

  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> low(n, Eigen::Vector2d(inf, inf)), high(n, -low[0]);
  std::vector<std::array<Eigen::Vector2d, 3>> out(obj.vt.size());
  for (std::size_t f = 0; f < out.size(); ++f) {
    const Index k = obj.face_chart[f];
    const JsonChart& c = atlas.charts[k];
    const atlas::TextureSize& t = atlas.textures[c.placement.texture];
    const auto x = static_cast<double>(c.placement.x), y = static_cast<double>(c.placement.y);
    for (std::size_t i = 0; i < 3; ++i) {
      // vt = ((X + 0.5) / W, (Y + 0.5) / H) with (X, Y) = (x + i, y + j), or (x + h - j, y + i)
      // turned (atlas::atlas_position()).
      const double px = obj.vt[f][i].x() * static_cast<double>(t.width) - 0.5;
      const double py = obj.vt[f][i].y() * static_cast<double>(t.height) - 0.5;
      out[f][i] = c.placement.rotated
                      ? Eigen::Vector2d(py - y, x + static_cast<double>(c.height) - px)
                      : Eigen::Vector2d(px - x, py - y);
      low[k] = low[k].cwiseMin(out[f][i]);
      high[k] = high[k].cwiseMax(out[f][i]);
    }
  }
  for (Index k = 0; k < n; ++k) {
    const JsonChart& c = atlas.charts[k];
    const double tol = texel_tolerance(atlas, k);
    const Eigen::Vector2d span = high[k] - low[k];
    const std::string where = fmt::format("chart {}", k);
    if (std::abs(span.x() - static_cast<double>(c.width)) > tol)
      throw InputError(
          json_file, 0, where,
          fmt::format("\"w\" is {} but its UVs span {:.9g} texels", c.width, span.x()));
    if (std::abs(span.y() - static_cast<double>(c.height)) > tol)
      throw InputError(
          json_file, 0, where,
          fmt::format("\"h\" is {} but its UVs span {:.9g} texels", c.height, span.y()));
    if (low[k].norm() > tol)
      throw InputError(
          json_file, 0, where,
          fmt::format("its UVs start at texel ({:.9g}, {:.9g}) of its rectangle, not at (0, 0): "
                      "\"x\", \"y\" or \"rotated\" disagree with mesh.obj",
                      low[k].x(), low[k].y()));
  }
  return out;
}

cluster::Clustering folder_clustering(const Mesh& mesh, const std::vector<Index>& face_chart,
                                      const std::vector<std::array<Eigen::Vector2d, 3>>& texels,
                                      const AtlasJson& atlas) {
  cluster::Clustering c;
  c.face_cluster = face_chart;
  c.clusters.resize(atlas.charts.size());
  c.by_criteria.assign(mesh.num_faces(), 1);
  for (Face f : mesh.faces()) {
    cluster::Cluster& k = c.clusters[face_chart[f.idx()]];
    k.faces.push_back(f);
    k.area += mesh::face_area(mesh, f);
  }
  for (std::size_t k = 0; k < c.clusters.size(); ++k)
    c.clusters[k].extent = Eigen::Vector2d(static_cast<double>(atlas.charts[k].width),
                                           static_cast<double>(atlas.charts[k].height)) /
                           atlas.gamma;
  // A seam: the chart's faces on both sides of the edge put an end of it at different texels
  // (the writer gives a vertex one vt per chart unless a seam passes through it).
  c.edge_seam.assign(mesh.num_edges(), 0);
  const auto uv_at = [&](Face f, Vertex v) {
    return texels[f.idx()][static_cast<std::size_t>(mesh.corner_index(f, v))];
  };
  for (Edge e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e, 0);
    const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    if (!f.is_valid() || !g.is_valid() || face_chart[f.idx()] != face_chart[g.idx()]) continue;
    const Vertex a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    if (uv_at(f, a) != uv_at(g, a) || uv_at(f, b) != uv_at(g, b)) c.edge_seam[e.idx()] = 1;
  }
  return c;
}

}  // namespace rectatlas::cli
