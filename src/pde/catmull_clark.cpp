// Catmull–Clark refinement: by hand (catmull_clark_refine.cpp) for the refined mesh alone, through
// OpenSubdiv's Far API (TopologyRefiner + PrimvarRefiner) when the limit is wanted.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/catmull_clark.h>

#include <fmt/format.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <Eigen/Geometry>

#include <limits>
#include <memory>

#include "pde/catmull_clark_refine.h"

namespace rectatlas::pde {

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// The value type PrimvarRefiner interpolates; its method names are OpenSubdiv's.
// NOLINTBEGIN(readability-identifier-naming)
struct Point {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  void Clear() { p.setZero(); }
  void AddWithWeight(const Point& src, double w) { p += w * src.p; }
};
// NOLINTEND(readability-identifier-naming)

}  // namespace

CatmullClarkResult catmull_clark(const PolygonMesh& mesh, const CatmullClarkOptions& options) {
  if (options.levels < 1 || options.levels > 6)
    throw UsageError(
        fmt::format("catmull-clark: levels must be in 1 … 6 (got {})", options.levels));
  if (mesh.num_faces() == 0) throw UsageError("catmull-clark: the mesh has no faces");
  constexpr auto kMaxInt = static_cast<std::size_t>(std::numeric_limits<int>::max());
  if (mesh.num_vertices() > kMaxInt || mesh.face_vertices.size() > kMaxInt)
    throw UsageError("catmull-clark: the mesh is larger than OpenSubdiv's int indices");
  const mesh::Stopwatch clock;
  std::vector<int> sizes(mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_size(f) < 3)
      throw UsageError(fmt::format("catmull-clark: face {} has {} vertices", f, mesh.face_size(f)));
    sizes[f] = static_cast<int>(mesh.face_size(f));
  }
  std::vector<Far::Index> corners(mesh.face_vertices.size());
  for (std::size_t c = 0; c < corners.size(); ++c) {
    if (mesh.face_vertices[c] >= mesh.num_vertices())
      throw UsageError(fmt::format("catmull-clark: corner {} names vertex {} of {}", c,
                                   mesh.face_vertices[c], mesh.num_vertices()));
    corners[c] = static_cast<Far::Index>(mesh.face_vertices[c]);
  }

  if (!options.limit) {
    CatmullClarkResult result;
    result.mesh = detail::refine_uniform(mesh, options.levels);
    result.seconds = clock.seconds();
    return result;
  }

  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = static_cast<int>(mesh.num_vertices());
  descriptor.numFaces = static_cast<int>(mesh.num_faces());
  descriptor.numVertsPerFace = sizes.data();
  descriptor.vertIndicesPerFace = corners.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  const std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(descriptor, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) throw MethodError("catmull-clark: OpenSubdiv rejected the mesh's topology");
  Far::TopologyRefiner::UniformOptions uniform(options.levels);
  // The limit needs the last level's full topology (its vertex neighbourhoods).
  uniform.fullTopologyInLastLevel = options.limit;
  refiner->RefineUniform(uniform);

  // Levels 0 … L in one buffer, each level's vertices after the previous level's.
  std::vector<Point> points(static_cast<std::size_t>(refiner->GetNumVerticesTotal()));
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) points[v].p = mesh.positions[v];
  const Far::PrimvarRefinerReal<double> primvar(*refiner);
  Point* src = points.data();
  for (int level = 1; level <= options.levels; ++level) {
    Point* dst = src + refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  const Far::TopologyLevel& last = refiner->GetLevel(options.levels);
  const auto n = static_cast<std::size_t>(last.GetNumVertices());

  CatmullClarkResult result;
  PolygonMesh& out = result.mesh;
  out.positions.resize(n);
  if (options.limit) {
    std::vector<Point> limit(n), du(n), dv(n);
    primvar.Limit(src, limit, du, dv);
    result.refined_positions.resize(n);
    result.normals.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
      result.refined_positions[v] = src[v].p;
      out.positions[v] = limit[v].p;
      const auto vi = static_cast<Far::Index>(v);
      Eigen::Vector3d normal = du[v].p.cross(dv[v].p);
      // At a vertex of valence 2 the limit tangents are parallel or their frame flips: the
      // normal there is the mean of its faces' normals on the limit positions.
      if (last.GetVertexEdges(vi).size() < 3) {
        normal.setZero();
        for (const Far::Index f : last.GetVertexFaces(vi)) {
          const Far::ConstIndexArray q = last.GetFaceVertices(f);
          normal +=
              (limit[static_cast<std::size_t>(q[2])].p - limit[static_cast<std::size_t>(q[0])].p)
                  .cross(limit[static_cast<std::size_t>(q[3])].p -
                         limit[static_cast<std::size_t>(q[1])].p);
        }
      }
      const double length = normal.norm();
      result.normals[v] = length > 0.0 ? Eigen::Vector3d(normal / length) : normal;
    }
  } else {
    for (std::size_t v = 0; v < n; ++v) out.positions[v] = src[v].p;
  }
  const int faces = last.GetNumFaces();
  out.face_start.reserve(static_cast<std::size_t>(faces) + 1);
  out.face_vertices.reserve(4 * static_cast<std::size_t>(faces));
  for (int f = 0; f < faces; ++f) {
    const Far::ConstIndexArray v = last.GetFaceVertices(f);
    for (int c = 0; c < v.size(); ++c)
      out.face_vertices.push_back(static_cast<std::uint32_t>(v[c]));
    out.face_start.push_back(static_cast<std::uint32_t>(out.face_vertices.size()));
  }
  result.seconds = clock.seconds();
  return result;
}

}  // namespace rectatlas::pde
