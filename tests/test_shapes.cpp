// Procedural shapes: exact counts and topology of the small shapes, and the properties the demo
// shapes promise to the pipeline (resolution, topology, no degenerate or sliver triangles,
// determinism).

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace rectatlas {
namespace {

using shapes::Shape;

//! Sum of the signed volumes of the tetrahedra (origin, triangle): positive when a closed mesh's
//! triangles are counter-clockwise seen from outside.
double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  for (Face f : mesh.faces()) {
    const auto [a, b, c] = mesh.vertices(f);
    v += mesh.position(a).dot(mesh.position(b).cross(mesh.position(c))) / 6.0;
  }
  return v;
}

//! Smallest interior angle over all triangles, in degrees.
double min_angle_degrees(const Mesh& mesh) {
  double worst = 180.0;
  for (Face f : mesh.faces()) {
    const auto vs = mesh.vertices(f);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.position(vs[static_cast<std::size_t>(k)]);
      const Eigen::Vector3d u = mesh.position(vs[static_cast<std::size_t>((k + 1) % 3)]) - p;
      const Eigen::Vector3d w = mesh.position(vs[static_cast<std::size_t>((k + 2) % 3)]) - p;
      worst = std::min(worst, std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / std::numbers::pi);
    }
  }
  return worst;
}

struct SmallCase {
  std::string name;
  std::function<Mesh()> make;
  std::size_t vertices;
  std::size_t edges;
  std::size_t faces;
  std::size_t boundary_loops;
  long genus;
  double min_angle;  //!< the exact minimum angle of the construction, degrees
};

std::vector<SmallCase> small_cases() {
  // Quad-based shapes split each cell into two right triangles, whose smallest angle is
  // atan(short side / long side) of the cell.
  const double deg = 180.0 / std::numbers::pi;
  return {
      {"tetrahedron", [] { return shapes::tetrahedron(); }, 4, 6, 4, 0, 0, 60.0},
      {"single_triangle", [] { return shapes::single_triangle(); }, 3, 3, 1, 1, 0, 45.0},
      // 3 × 2 cells of 1/3 × 1/2: right triangles with legs 1/3 and 1/2.
      {"grid_3x2", [] { return shapes::grid(3, 2); }, 12, 23, 12, 1, 0, std::atan(2.0 / 3.0) * deg},
      {"cube_1", [] { return shapes::cube(1); }, 8, 18, 12, 0, 0, 45.0},
      {"cube_3", [] { return shapes::cube(3); }, 56, 162, 108, 0, 0, 45.0},
      // Cells of chord 2 sin(pi/8) by 1/3.
      {"cylinder_8x3", [] { return shapes::cylinder(8, 3); }, 32, 80, 48, 2, 0,
       std::atan((1.0 / 3.0) / (2.0 * std::sin(std::numbers::pi / 8.0))) * deg},
      // V = n_around (n_along - 1) + 2, F = 2 n_around (n_along - 1).
      {"sphere_8x6", [] { return shapes::sphere(8, 6); }, 42, 120, 80, 0, 0, 30.0},
      {"torus_16x8", [] { return shapes::torus(16, 8); }, 128, 384, 256, 0, 1, 25.0},
      // 13 unit cubes: 26 squares on top and bottom, 16 around, 4 in each hole; χ = −2.
      {"holed_plate_2", [] { return shapes::holed_plate(2); }, 48, 150, 100, 0, 2, 45.0},
  };
}

class ShapesSmall : public testing::TestWithParam<SmallCase> {};

TEST_P(ShapesSmall, CountsTopologyAndInvariants) {
  const SmallCase& c = GetParam();
  const Mesh mesh = c.make();
  EXPECT_EQ(mesh.check_invariants(), "");
  EXPECT_EQ(mesh.num_vertices(), c.vertices);
  EXPECT_EQ(mesh.num_edges(), c.edges);
  EXPECT_EQ(mesh.num_faces(), c.faces);
  const mesh::Topology topo = mesh::topology(mesh);
  ASSERT_EQ(topo.components.size(), 1U);
  EXPECT_EQ(topo.isolated_vertices, 0U);
  EXPECT_EQ(topo.boundary_loops, c.boundary_loops);
  EXPECT_EQ(topo.genus, c.genus);
  // The constructions' angles are known; a looser bound would hide a wrong diagonal.
  EXPECT_GE(min_angle_degrees(mesh), c.min_angle - 0.1);
  if (c.boundary_loops == 0) {
    EXPECT_GT(signed_volume(mesh), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapesSmall, testing::ValuesIn(small_cases()),
                         [](const auto& info) { return info.param.name; });

TEST(ShapesSmallGeometry, TetrahedronIsRegularWithUnitEdges) {
  const Mesh mesh = shapes::tetrahedron();
  for (Edge e : mesh.edges()) EXPECT_NEAR(mesh::edge_length(mesh, e), 1.0, 1e-12);
  EXPECT_NEAR(signed_volume(mesh), 1.0 / (6.0 * std::sqrt(2.0)), 1e-12);
}

TEST(ShapesSmallGeometry, FlatShapesFaceUp) {
  for (const Mesh& mesh : {shapes::single_triangle(), shapes::grid(4, 3, 2.0, 0.5)}) {
    for (Face f : mesh.faces()) EXPECT_NEAR(mesh::face_normal(mesh, f).z(), 1.0, 1e-12);
  }
  const Mesh g = shapes::grid(4, 3, 2.0, 0.5);
  EXPECT_NEAR(mesh::total_area(g), 1.0, 1e-12);
  const mesh::BoundingBox box = mesh::bounding_box(g);
  EXPECT_EQ(box.min, Eigen::Vector3d(0.0, 0.0, 0.0));
  EXPECT_EQ(box.max, Eigen::Vector3d(2.0, 0.5, 0.0));
}

TEST(ShapesSmallGeometry, CubeSpansMinusOneToOne) {
  const Mesh mesh = shapes::cube(4);
  EXPECT_EQ(mesh.num_faces(), 12U * 16U);
  EXPECT_NEAR(signed_volume(mesh), 8.0, 1e-12);
  EXPECT_NEAR(mesh::total_area(mesh), 24.0, 1e-12);
}

TEST(ShapesSmallGeometry, CylinderNormalsPointAwayFromTheAxis) {
  const Mesh mesh = shapes::cylinder(12, 4, 2.0, 3.0);
  for (Vertex v : mesh.vertices()) {
    const Eigen::Vector3d& p = mesh.position(v);
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 2.0, 1e-12);
    EXPECT_GE(p.z(), 0.0);
    EXPECT_LE(p.z(), 3.0);
  }
  for (Face f : mesh.faces()) {
    const auto [a, b, c] = mesh.vertices(f);
    Eigen::Vector3d centre = (mesh.position(a) + mesh.position(b) + mesh.position(c)) / 3.0;
    centre.z() = 0.0;
    EXPECT_GT(mesh::face_normal(mesh, f).dot(centre), 0.0);
  }
}

TEST(ShapesSmallGeometry, SphereAndTorusVerticesLieOnTheSurface) {
  const Mesh s = shapes::sphere(10, 7, 2.5);
  for (Vertex v : s.vertices()) EXPECT_NEAR(s.position(v).norm(), 2.5, 1e-12);
  const Mesh t = shapes::torus(20, 9, 2.0, 0.5);
  for (Vertex v : t.vertices()) {
    const Eigen::Vector3d& p = t.position(v);
    EXPECT_NEAR(std::hypot(std::hypot(p.x(), p.y()) - 2.0, p.z()), 0.5, 1e-12);
  }
  EXPECT_GT(signed_volume(t), 0.0);
}

TEST(ShapesSmallGeometry, RejectsDegenerateParameters) {
  EXPECT_THROW(shapes::grid(0, 3), UsageError);
  EXPECT_THROW(shapes::cube(0), UsageError);
  EXPECT_THROW(shapes::cylinder(2, 1), UsageError);
  EXPECT_THROW(shapes::sphere(8, 1), UsageError);
  EXPECT_THROW(shapes::torus(8, 2), UsageError);
  EXPECT_THROW(shapes::torus(8, 8, 1.0, 1.5), UsageError);
}

// -- built-in shapes ----------------------------------------------------------------------------

TEST(ShapesBuiltin, NamesRoundTrip) {
  ASSERT_EQ(shapes::all_shapes().size(), 3U);
  for (Shape s : shapes::all_shapes()) EXPECT_EQ(shapes::shape_from_name(shapes::shape_name(s)), s);
  EXPECT_EQ(shapes::shape_from_name("creature"), Shape::kCreature);
  EXPECT_EQ(shapes::shape_from_name("torus"), Shape::kTorus);
  EXPECT_EQ(shapes::shape_from_name("terrain"), Shape::kTerrain);
  EXPECT_EQ(shapes::shape_from_name("Creature"), std::nullopt);
  EXPECT_EQ(shapes::shape_from_name(""), std::nullopt);
}

TEST(ShapesBuiltin, TargetOutsideRangeThrowsUsageError) {
  for (Shape s : shapes::all_shapes()) {
    EXPECT_THROW(shapes::make_shape(s, 0), UsageError);
    EXPECT_THROW(shapes::make_shape(s, 999), UsageError);
    EXPECT_THROW(shapes::make_shape(s, 2000001), UsageError);
  }
}

struct BuiltinCase {
  Shape shape;
  std::size_t target;
};

class ShapesBuiltinAt : public testing::TestWithParam<BuiltinCase> {};

// Minimum triangle angle the built-in shapes must keep, in degrees. The base triangulations are
// near-isotropic (right isosceles box-sphere cells, near-square torus cells, equilateral disk
// triangles); the displacements have bounded slope (at most about 2.5, on limb flanks and the
// cliff), which stretches a triangle by at most sqrt(1 + 2.5²) ≈ 2.7 in one direction and leaves
// about 18° in the worst case (measured from 1K to 2M: creature 17.9°, torus 25.8°, terrain
// 19.1°). 12° keeps a margin for resolution-dependent sampling of the bumps and is far from the
// few-degree slivers that make cotangent weights and the stretch optimization of
// parameterization blow up.
constexpr double kMinAngleDegrees = 12.0;

TEST_P(ShapesBuiltinAt, ResolutionTopologyAndQuality) {
  const auto [shape, target] = GetParam();
  const Mesh mesh = shapes::make_shape(shape, target);
  EXPECT_EQ(mesh.check_invariants(), "");
  const double f = static_cast<double>(mesh.num_faces());
  EXPECT_GE(f, 0.9 * static_cast<double>(target));
  EXPECT_LE(f, 1.1 * static_cast<double>(target));

  const mesh::Topology topo = mesh::topology(mesh);
  ASSERT_EQ(topo.components.size(), 1U);
  EXPECT_EQ(topo.isolated_vertices, 0U);
  switch (shape) {
    case Shape::kCreature:
      EXPECT_EQ(topo.boundary_loops, 0U);
      EXPECT_EQ(topo.genus, 0);
      EXPECT_GT(signed_volume(mesh), 0.0);
      break;
    case Shape::kTorus:
      EXPECT_EQ(topo.boundary_loops, 0U);
      EXPECT_EQ(topo.genus, 1);
      EXPECT_GT(signed_volume(mesh), 0.0);
      break;
    case Shape::kTerrain:
      EXPECT_EQ(topo.boundary_loops, 1U);
      EXPECT_EQ(topo.genus, 0);
      // A height field: every triangle faces up.
      for (Face face : mesh.faces()) ASSERT_GT(mesh::face_normal(mesh, face).z(), 0.0);
      break;
  }

  const double diag = mesh::bounding_box(mesh).diagonal();
  double min_area = std::numeric_limits<double>::infinity();
  for (Face face : mesh.faces()) min_area = std::min(min_area, mesh::face_area(mesh, face));
  EXPECT_GT(min_area, 1e-12 * diag * diag);
  EXPECT_GT(min_angle_degrees(mesh), kMinAngleDegrees);
}

TEST_P(ShapesBuiltinAt, Deterministic) {
  const auto [shape, target] = GetParam();
  const Mesh a = shapes::make_shape(shape, target);
  const Mesh b = shapes::make_shape(shape, target);
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  // Bit-identical, not merely close: exact equality of doubles.
  EXPECT_TRUE(a.positions() == b.positions());
  for (Face face : a.faces()) ASSERT_EQ(a.vertices(face), b.vertices(face));
}

std::vector<BuiltinCase> builtin_cases() {
  std::vector<BuiltinCase> out;
  for (Shape s : shapes::all_shapes()) {
    for (std::size_t target : {1000U, 20000U, 200000U}) out.push_back({s, target});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapesBuiltinAt, testing::ValuesIn(builtin_cases()),
                         [](const auto& info) {
                           return std::string(shapes::shape_name(info.param.shape)) + "_" +
                                  std::to_string(info.param.target);
                         });

TEST(ShapesBuiltin, LargestResolutionIsWithinTenPercent) {
  for (Shape s : shapes::all_shapes()) {
    const Mesh mesh = shapes::make_shape(s, 2000000);
    EXPECT_GE(mesh.num_faces(), 1800000U) << shapes::shape_name(s);
    EXPECT_LE(mesh.num_faces(), 2200000U) << shapes::shape_name(s);
  }
}

TEST(ShapesBuiltin, EveryTargetInASweepIsWithinTenPercent) {
  // The resolution is rounded from a grid size; the rounding error is worst at the low end.
  for (Shape s : shapes::all_shapes()) {
    for (std::size_t target = 1000; target <= 3000; target += 37) {
      const Mesh mesh = shapes::make_shape(s, target);
      const double ratio = static_cast<double>(mesh.num_faces()) / static_cast<double>(target);
      EXPECT_NEAR(ratio, 1.0, 0.1) << shapes::shape_name(s) << " at " << target;
    }
  }
}

}  // namespace
}  // namespace rectatlas
