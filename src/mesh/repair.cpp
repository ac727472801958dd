#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/repair.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "mesh/repair_internal.h"
#include "mesh/triangulate.h"

namespace rectatlas::mesh {
namespace {

using detail::RepairTriangles;

void check_fatal(const PolygonSoup& soup, const RepairOptions& options) {
  const std::string& src = options.source;
  for (std::size_t v = 0; v < soup.positions.size(); ++v) {
    const Eigen::Vector3d& p = soup.positions[v];
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(p[k]))
        throw InputError(src, 0, fmt::format("vertex {}", v), "coordinate is NaN");
      if (std::isinf(p[k]))
        throw InputError(src, 0, fmt::format("vertex {}", v), "coordinate is infinite");
    }
  }
  if (soup.face_start.empty() || soup.face_start.front() != 0 ||
      soup.face_start.back() != soup.face_vertices.size())
    throw InputError(src, 0, "", "face offsets do not match the corner array");
  if (!soup.face_texcoords.empty() && soup.face_texcoords.size() != soup.face_vertices.size())
    throw InputError(src, 0, "", "texture coordinate indices do not match the corners");
  if (!soup.face_groups.empty() && soup.face_groups.size() != soup.num_faces())
    throw InputError(src, 0, "", "face groups do not match the faces");
  const std::size_t nv = soup.positions.size();
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    if (soup.face_start[f + 1] < soup.face_start[f])
      throw InputError(src, 0, "", "face offsets decrease");
    if (soup.face_size(f) < 3)
      throw InputError(src, 0, fmt::format("face {}", f),
                       fmt::format("has {} vertices, at least 3 are needed", soup.face_size(f)));
    for (std::uint32_t c = soup.face_start[f]; c < soup.face_start[f + 1]; ++c) {
      if (soup.face_vertices[c] >= nv)
        throw InputError(src, 0, fmt::format("face {}", f),
                         fmt::format("vertex index {} out of range (the mesh has {} vertices)",
                                     soup.face_vertices[c], nv));
      if (!soup.face_texcoords.empty() && soup.face_texcoords[c] != kNoIndex &&
          soup.face_texcoords[c] >= soup.texcoords.size())
        throw InputError(src, 0, fmt::format("face {}", f),
                         fmt::format("texture coordinate index {} out of range (there are {})",
                                     soup.face_texcoords[c], soup.texcoords.size()));
    }
    if (!soup.face_groups.empty() && soup.face_groups[f] >= soup.group_names.size())
      throw InputError(src, 0, fmt::format("face {}", f), "group index out of range");
  }
  if (soup.num_faces() == 0) throw InputError(src, 0, "", "the mesh has no faces");
}

// Maps each vertex to the first vertex within `distance` of it (itself when none), in input order.
std::vector<Index> weld_map(const std::vector<Eigen::Vector3d>& positions, double distance) {
  std::vector<Index> map(positions.size());
  struct Key {
    std::int64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      // Unsigned arithmetic: the products wrap instead of overflowing.
      const auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v); };
      return static_cast<std::size_t>(u(k.x) * 73856093ULL ^ u(k.y) * 19349663ULL ^
                                      u(k.z) * 83492791ULL);
    }
  };
  if (distance <= 0.0) {
    // Identical positions: hash the exact bits (+0 and -0 compare equal and are merged too).
    std::unordered_map<Key, Index, KeyHash> first;
    first.reserve(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
      Key k{};
      const Eigen::Vector3d p = positions[v] + Eigen::Vector3d::Zero();  // -0 + 0 = +0
      std::memcpy(&k.x, &p[0], 8);
      std::memcpy(&k.y, &p[1], 8);
      std::memcpy(&k.z, &p[2], 8);
      map[v] = first.emplace(k, static_cast<Index>(v)).first->second;
    }
    return map;
  }
  std::unordered_map<Key, std::vector<Index>, KeyHash> cells;
  // Clamped so that a vertex far from the rest (an unreferenced one, or a huge coordinate
  // against a tiny tolerance) still has a cell; clamped cells only hold more candidates.
  const auto coordinate = [distance](double x) {
    constexpr double kLimit = 4611686018427387904.0;  // 2^62
    return static_cast<std::int64_t>(std::clamp(std::floor(x / distance), -kLimit, kLimit));
  };
  const auto cell = [&](const Eigen::Vector3d& p) {
    return Key{coordinate(p.x()), coordinate(p.y()), coordinate(p.z())};
  };
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Key c = cell(positions[v]);
    Index found = kInvalidIndex;
    for (int dx = -1; dx <= 1 && found == kInvalidIndex; ++dx)
      for (int dy = -1; dy <= 1 && found == kInvalidIndex; ++dy)
        for (int dz = -1; dz <= 1 && found == kInvalidIndex; ++dz) {
          const auto it = cells.find(Key{c.x + dx, c.y + dy, c.z + dz});
          if (it == cells.end()) continue;
          for (Index r : it->second)
            if ((positions[r] - positions[v]).norm() <= distance) {
              found = r;
              break;
            }
        }
    if (found == kInvalidIndex) {
      cells[c].push_back(static_cast<Index>(v));
      found = static_cast<Index>(v);
    }
    map[v] = found;
  }
  return map;
}

// The bounding box of the referenced vertices, measured in a frame scaled by a power of two
// (exact) so that its largest coordinate is below 1 in magnitude: edge vectors, cross products
// and the diagonal then neither overflow for coordinates near 1e300 nor underflow for ones near
// 1e-300, and ratios between them are what they would be in exact arithmetic.
struct Frame {
  double scale = 1.0;     // multiply a position by this to get its scaled coordinates
  double diagonal = 0.0;  // of the referenced vertices, in scaled units
  Eigen::Vector3d scaled(const Eigen::Vector3d& p) const { return p * scale; }
};

Frame referenced_frame(const PolygonSoup& soup) {
  Frame frame;
  if (soup.face_vertices.empty()) return frame;
  double largest = 0.0;
  for (Index v : soup.face_vertices)
    largest = std::max(largest, soup.positions[v].cwiseAbs().maxCoeff());
  // The exponent is clamped to what a double can hold: the smallest subnormals still come out
  // near 1e-12, far from underflowing in a cross product.
  if (largest > 0.0) frame.scale = std::ldexp(1.0, std::min(-std::ilogb(largest) - 1, 1023));
  Eigen::Vector3d lo = frame.scaled(soup.positions[soup.face_vertices[0]]);
  Eigen::Vector3d hi = lo;
  for (Index v : soup.face_vertices) {
    lo = lo.cwiseMin(frame.scaled(soup.positions[v]));
    hi = hi.cwiseMax(frame.scaled(soup.positions[v]));
  }
  frame.diagonal = (hi - lo).norm();
  return frame;
}

// The weld distance in file units; the largest double when the diagonal itself is too large to
// represent (coordinates of both signs near the largest double).
double weld_distance(const Frame& frame, double tolerance) {
  if (!(tolerance > 0.0)) return 0.0;
  const double distance = tolerance * frame.diagonal / frame.scale;
  return std::isfinite(distance) ? distance : std::numeric_limits<double>::max();
}

[[noreturn]] void reject(const RepairOptions& options, std::size_t face, const std::string& what) {
  throw InputError(options.source, 0, fmt::format("face {}", face), what);
}

RepairTriangles triangulate(const PolygonSoup& soup, const std::vector<Index>& vertex_map,
                            const Frame& frame, const RepairOptions& options,
                            RepairReport& report) {
  ValidationReport& found = report.input;
  RepairTriangles tris;
  tris.vertices.reserve(soup.face_vertices.size() - 2 * soup.num_faces());
  tris.corners.reserve(tris.vertices.capacity());
  tris.source_face.reserve(tris.vertices.capacity());
  std::vector<std::array<Index, 3>> local;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    const std::uint32_t begin = soup.face_start[f];
    const std::size_t n = soup.face_size(f);
    local.clear();
    if (n == 3) {
      local.push_back({0, 1, 2});
    } else {
      ++found.polygons;
      points.clear();
      // Scaled and relative to the first corner: the plane and the ears come out the same for a
      // polygon near 1e300, near 1e-300 or far from the origin as for one at unit size.
      const Eigen::Vector3d origin = frame.scaled(soup.positions[soup.face_vertices[begin]]);
      for (std::size_t k = 0; k < n; ++k)
        points.push_back(frame.scaled(soup.positions[soup.face_vertices[begin + k]]) - origin);
      if (!detail::triangulate_polygon(points, local)) {
        if (options.strict)
          reject(options, f,
                 "the polygon is self-intersecting or degenerate: only a fan of overlapping "
                 "triangles covers it (rejected by --strict)");
        ++report.polygons_triangulated_as_fans;
      }
      report.triangles_from_polygons += local.size();
    }
    for (const auto& t : local) {
      std::array<Index, 3> vs{}, cs{};
      for (int k = 0; k < 3; ++k) {
        cs[k] = begin + t[k];
        vs[k] = vertex_map[soup.face_vertices[cs[k]]];
      }
      tris.vertices.push_back(vs);
      tris.corners.push_back(cs);
      tris.source_face.push_back(static_cast<Index>(f));
    }
  }
  tris.removed.assign(tris.vertices.size(), 0);
  return tris;
}

// Areas are compared in the scaled frame (see Frame), where they cannot overflow or underflow.
void remove_degenerate(const PolygonSoup& soup, RepairTriangles& tris, const Frame& frame,
                       const RepairOptions& options, ValidationReport& found) {
  const double min_double_area = 2.0 * options.degenerate_area * frame.diagonal * frame.diagonal;
  for (std::size_t t = 0; t < tris.vertices.size(); ++t) {
    const auto& v = tris.vertices[t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      if (options.strict)
        reject(
            options, tris.source_face[t],
            fmt::format("triangle ({}, {}, {}) repeats a vertex (degenerate; rejected by --strict)",
                        v[0], v[1], v[2]));
      ++found.repeated_index_faces;
      tris.removed[t] = 1;
      continue;
    }
    const Eigen::Vector3d p = frame.scaled(soup.positions[v[0]]);
    const double doubled = (frame.scaled(soup.positions[v[1]]) - p)
                               .cross(frame.scaled(soup.positions[v[2]]) - p)
                               .norm();
    if (!(doubled > min_double_area)) {
      if (options.strict)
        reject(options, tris.source_face[t],
               fmt::format("triangle ({}, {}, {}) has zero area (degenerate; rejected by --strict)",
                           v[0], v[1], v[2]));
      ++found.zero_area_faces;
      tris.removed[t] = 1;
    }
  }
}

void add_warning(RepairReport& report, std::size_t count, const char* what) {
  if (count > 0) report.warnings.push_back(fmt::format("{} {}", count, what));
}

}  // namespace

RepairResult repair(const PolygonSoup& soup, const RepairOptions& options) {
  check_fatal(soup, options);
  RepairResult result;
  RepairReport& report = result.report;
  ValidationReport& found = report.input;
  found.vertices = soup.positions.size();
  found.faces = soup.num_faces();
  {
    std::vector<char> used(soup.positions.size(), 0);
    for (Index v : soup.face_vertices) used[v] = 1;
    for (char u : used) found.referenced_vertices += static_cast<std::size_t>(u);
  }
  const Frame frame = referenced_frame(soup);

  std::vector<Index> vertex_map(soup.positions.size());
  for (std::size_t v = 0; v < vertex_map.size(); ++v) vertex_map[v] = static_cast<Index>(v);
  if (options.weld_vertices) {
    vertex_map = weld_map(soup.positions, weld_distance(frame, options.weld_tolerance));
    for (std::size_t v = 0; v < vertex_map.size(); ++v)
      if (vertex_map[v] != v) ++report.vertices_welded;
  }

  RepairTriangles tris = triangulate(soup, vertex_map, frame, options, report);
  remove_degenerate(soup, tris, frame, options, found);
  detail::ManifoldResult manifold =
      detail::make_manifold(tris, soup.positions.size(), options, report);
  report.faces_removed = found.repeated_index_faces + found.zero_area_faces + found.duplicate_faces;
  if (manifold.triangles.empty())
    throw InputError(options.source, 0, "",
                     fmt::format("no valid faces remain ({} removed as degenerate or duplicate)",
                                 report.faces_removed));

  std::vector<Eigen::Vector3d> positions(manifold.source_vertex.size());
  for (std::size_t v = 0; v < positions.size(); ++v)
    positions[v] = soup.positions[manifold.source_vertex[v]];
  try {
    result.mesh = Mesh::from_triangles(std::move(positions), manifold.triangles);
  } catch (const InputError& e) {
    throw InputError(options.source, 0, e.element(), e.reason());
  }
  result.source_vertex = std::move(manifold.source_vertex);
  result.source_face = std::move(manifold.source_face);

  if (!soup.face_texcoords.empty()) {
    result.corner_texcoords =
        result.mesh.add_halfedge_attribute<Eigen::Vector2d>(Eigen::Vector2d::Zero());
    for (Face f : result.mesh.faces()) {
      const auto hs = result.mesh.halfedges(f);  // towards corners 1, 2, 0
      for (int k = 0; k < 3; ++k) {
        const Index t = soup.face_texcoords[manifold.corners[f.idx()][k]];
        if (t != kNoIndex) result.corner_texcoords[hs[(k + 2) % 3]] = soup.texcoords[t];
      }
    }
  }
  if (!soup.face_groups.empty()) {
    result.face_groups = result.mesh.add_face_attribute<std::uint32_t>(0);
    for (Face f : result.mesh.faces())
      result.face_groups[f] = soup.face_groups[result.source_face[f.idx()]];
    result.group_names = soup.group_names;
  }

  report.read_warnings = soup.warnings;
  report.warnings = soup.warnings;
  add_warning(report, report.triangles_from_polygons, "triangles made from polygons");
  add_warning(report, report.polygons_triangulated_as_fans,
              "self-intersecting or degenerate polygons triangulated as fans");
  add_warning(report, found.repeated_index_faces, "faces with a repeated vertex removed");
  add_warning(report, found.zero_area_faces, "zero-area faces removed");
  add_warning(report, found.duplicate_faces, "duplicate faces removed");
  add_warning(report, report.vertices_welded, "duplicate vertices welded");
  add_warning(report, report.unreferenced_vertices_removed, "unreferenced vertices dropped");
  add_warning(report, found.nonmanifold_edges, "non-manifold edges split apart");
  add_warning(report, found.nonmanifold_vertices, "non-manifold vertices split apart");
  add_warning(report, report.faces_flipped, "faces re-oriented");
  return result;
}

ValidationReport validate(const PolygonSoup& soup, const RepairOptions& options) {
  RepairOptions lenient = options;
  lenient.strict = false;
  // Finding every defect takes the same passes as fixing them; the fixed mesh is discarded.
  return repair(soup, lenient).report.input;
}

}  // namespace rectatlas::mesh
