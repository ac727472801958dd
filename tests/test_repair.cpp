#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "helpers.h"

namespace rectatlas {
namespace {

using test::make_soup;

std::string repair_error(const PolygonSoup& soup, mesh::RepairOptions options = {}) {
  try {
    (void)mesh::repair(soup, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const std::vector<Eigen::Vector3d> kSquare = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

TEST(Repair, CleanInputIsUnchanged) {
  const auto soup = make_soup(kSquare, {{0, 1, 2}, {0, 2, 3}});
  const auto r = mesh::repair(soup);
  EXPECT_TRUE(r.report.input.is_clean());
  EXPECT_TRUE(r.report.warnings.empty());
  EXPECT_EQ(r.mesh.num_faces(), 2U);
  EXPECT_EQ(r.mesh.positions(), kSquare);
  EXPECT_EQ(r.source_face, (std::vector<Index>{0, 1}));
  EXPECT_EQ(r.mesh.check_invariants(), "");
}

TEST(Repair, PolygonsAreTriangulatedKeepingAreaAndOrientation) {
  // An L-shaped hexagon: non-convex, a fan from vertex 0 would fold.
  const auto soup = make_soup({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}},
                              {{0, 1, 2, 3, 4, 5}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.polygons, 1U);
  EXPECT_EQ(r.report.triangles_from_polygons, 4U);
  EXPECT_EQ(r.mesh.num_faces(), 4U);
  EXPECT_NEAR(mesh::total_area(r.mesh), 3.0, 1e-12);
  for (Face f : r.mesh.faces()) EXPECT_GT(mesh::face_normal(r.mesh, f).z(), 0.99);
}

TEST(Repair, PolygonsWithStraightCornersGetNoFlatTriangles) {
  // An n-gon of spot's quad mesh at 256 texels (the ring around a sample of valence 3): its
  // corner 4 is straight, three samples along a texel row of one flat triangle. Ear clipping
  // alone ended with a flat triangle, which repair dropped, leaving a hole.
  const auto soup = make_soup({{0.18424530914487083, -0.62289270875906322, 0.65843487650645594},
                               {0.17800982954969199, -0.63215936025290953, 0.66217447174728927},
                               {0.16972002921142482, -0.62343946759837832, 0.6624182448402417},
                               {0.16765751006108826, -0.61190997121866664, 0.66022621834386719},
                               {0.17620601243761541, -0.61144178348954625, 0.65800281500123903},
                               {0.18475451481414257, -0.61097359576042587, 0.65577941165861087}},
                              {{0, 1, 2, 3, 4, 5}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.zero_area_faces, 0U);
  EXPECT_EQ(r.mesh.num_faces(), 4U);
  const mesh::Topology t = mesh::topology(r.mesh);
  EXPECT_EQ(t.boundary_loops, 1U);
  EXPECT_EQ(t.boundary_edges, 6U);
}

TEST(Repair, DegenerateRepeatedAndDuplicateFacesAreRemovedAndCounted) {
  auto p = kSquare;
  p.push_back({0.5, 0, 0});  // on edge 0-1: triangle (0, 4, 1) has zero area
  const auto soup =
      make_soup(p, {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {0, 0, 2}, {2, 0, 1}, {3, 2, 0}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.zero_area_faces, 1U);
  EXPECT_EQ(r.report.input.repeated_index_faces, 1U);
  EXPECT_EQ(r.report.input.duplicate_faces, 2U);
  EXPECT_EQ(r.report.faces_removed, 4U);
  EXPECT_EQ(r.report.unreferenced_vertices_removed, 1U) << "vertex 4 only had a removed face";
  EXPECT_EQ(r.mesh.num_faces(), 2U);
  EXPECT_EQ(r.mesh.num_vertices(), 4U);
  EXPECT_EQ(r.report.warnings.size(), 4U);
}

TEST(Repair, UnreferencedVerticesAreDroppedInOrder) {
  auto p = kSquare;
  p.insert(p.begin(), Eigen::Vector3d(5, 5, 5));
  const auto soup = make_soup(p, {{1, 2, 3}, {1, 3, 4}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.vertices, 5U);
  EXPECT_EQ(r.report.input.referenced_vertices, 4U);
  EXPECT_EQ(r.report.unreferenced_vertices_removed, 1U);
  EXPECT_EQ(r.source_vertex, (std::vector<Index>{1, 2, 3, 4}));
  EXPECT_EQ(r.mesh.positions(), kSquare);
}

TEST(Repair, InconsistentOrientationIsFixedByTheMajority) {
  // Three triangles around the square's centre agree, one disagrees.
  const auto soup = make_soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}},
                              {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {0, 3, 4}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.inconsistent_edges, 2U);
  EXPECT_EQ(r.report.faces_flipped, 1U);
  EXPECT_EQ(r.report.components_reoriented, 1U);
  for (Face f : r.mesh.faces()) EXPECT_GT(mesh::face_normal(r.mesh, f).z(), 0.99);
  EXPECT_EQ(r.mesh.check_invariants(), "");
}

TEST(Repair, NonManifoldEdgeIsSplitApart) {
  // Three triangles on edge (0, 1): a "book" with three pages.
  const auto soup = make_soup({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}},
                              {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.nonmanifold_edges, 1U);
  EXPECT_EQ(r.mesh.check_invariants(), "");
  EXPECT_EQ(r.mesh.num_faces(), 3U) << "no face is lost";
  EXPECT_NEAR(mesh::total_area(r.mesh), 1.5, 1e-12);
  EXPECT_EQ(r.mesh.num_vertices(), 5U + r.report.vertices_added_by_split);
  EXPECT_GE(r.report.vertices_added_by_split, 2U);
  for (Index s : r.source_vertex) EXPECT_LT(s, 5U);
  mesh::RepairOptions strict;
  strict.strict = true;
  strict.source = "book.obj";
  EXPECT_EQ(repair_error(soup, strict),
            "book.obj: face 0: edge (0, 1) is shared by 3 faces (non-manifold; rejected by "
            "--strict)");
}

TEST(Repair, BowTieVertexIsSplit) {
  const auto soup =
      make_soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.nonmanifold_vertices, 1U);
  EXPECT_EQ(r.report.vertices_added_by_split, 1U);
  EXPECT_EQ(r.mesh.num_vertices(), 6U);
  EXPECT_EQ(r.source_vertex.back(), 0U);
  EXPECT_EQ(r.mesh.check_invariants(), "");
  EXPECT_EQ(mesh::topology(r.mesh).components.size(), 2U);
  mesh::RepairOptions strict;
  strict.strict = true;
  EXPECT_EQ(repair_error(soup, strict),
            "vertex 0: several fans of faces meet only at this vertex (non-manifold; rejected by "
            "--strict)");
}

TEST(Repair, NonOrientableSurfaceIsRejected) {
  mesh::RepairOptions options;
  options.source = "band.obj";
  const std::string message = repair_error(test::moebius(), options);
  EXPECT_NE(message.find("band.obj: face "), std::string::npos) << message;
  EXPECT_NE(message.find("non-orientable"), std::string::npos) << message;
}

TEST(Repair, FatalDefectsNameTheElement) {
  auto p = kSquare;
  p[2].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(repair_error(make_soup(p, {{0, 1, 2}})), "vertex 2: coordinate is NaN");
  p[2].y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(repair_error(make_soup(p, {{0, 1, 3}})), "vertex 2: coordinate is infinite");
  EXPECT_EQ(repair_error(make_soup(kSquare, {{0, 1, 2}, {0, 2, 9}})),
            "face 1: vertex index 9 out of range (the mesh has 4 vertices)");
  EXPECT_EQ(repair_error(make_soup(kSquare, {{0, 1}})),
            "face 0: has 2 vertices, at least 3 are needed");
  EXPECT_EQ(repair_error(make_soup(kSquare, {})), "the mesh has no faces");
  EXPECT_EQ(repair_error(make_soup({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, {{0, 1, 2}})),
            "no valid faces remain (1 removed as degenerate or duplicate)");
}

TEST(Repair, WeldingMergesDuplicateVertices) {
  // Two triangles of a square with their own copies of the diagonal's ends.
  const auto soup = make_soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                              {{0, 1, 2}, {3, 4, 5}});
  EXPECT_EQ(mesh::topology(mesh::repair(soup).mesh).components.size(), 2U);
  mesh::RepairOptions weld;
  weld.weld_vertices = true;
  const auto r = mesh::repair(soup, weld);
  EXPECT_EQ(r.report.vertices_welded, 2U);
  EXPECT_EQ(r.mesh.num_vertices(), 4U);
  EXPECT_EQ(mesh::topology(r.mesh).components.size(), 1U);

  auto near = soup;
  near.positions[3].x() += 1e-7;
  weld.weld_tolerance = 0.0;
  EXPECT_EQ(mesh::repair(near, weld).report.vertices_welded, 1U) << "exact welding only";
  weld.weld_tolerance = 1e-6;
  EXPECT_EQ(mesh::repair(near, weld).report.vertices_welded, 2U);
}

TEST(Repair, TexcoordsAndGroupsAreCarried) {
  auto soup = make_soup(kSquare, {{0, 1, 2}, {0, 2, 3}});
  soup.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  soup.face_texcoords = {0, 1, 2, 0, 2, 3};
  soup.group_names = {"left", "right"};
  soup.face_groups = {1, 0};
  const auto r = mesh::repair(soup);
  ASSERT_FALSE(r.corner_texcoords.empty());
  for (Halfedge h : r.mesh.halfedges()) {
    if (r.mesh.is_boundary(h)) continue;
    EXPECT_EQ(r.corner_texcoords[h], r.mesh.position(r.mesh.to_vertex(h)).head<2>());
  }
  ASSERT_FALSE(r.face_groups.empty());
  EXPECT_EQ(r.face_groups[Face(0)], 1U);
  EXPECT_EQ(r.face_groups[Face(1)], 0U);
  EXPECT_EQ(r.group_names, soup.group_names);
}

TEST(Repair, ToleranceIsRelativeToScale) {
  for (double scale : {1e-4, 1.0, 1e4}) {
    auto p = kSquare;
    p.push_back({0.5, 1e-15, 0});  // a sliver whose relative area is below the threshold
    for (auto& x : p) x *= scale;
    const auto r = mesh::repair(make_soup(p, {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}}));
    EXPECT_EQ(r.report.input.zero_area_faces, 1U) << "scale " << scale;
    EXPECT_EQ(r.mesh.num_faces(), 2U);
  }
}

// The area test is scale-relative, so it must hold at any scale a double can represent: at
// 1e300 the cross product of the edges overflowed to infinity and at 1e-300 it underflowed to 0,
// and a valid triangle was removed as "degenerate or duplicate".
TEST(Repair, TrianglesNearTheLimitsOfDoubleAreKept) {
  for (double scale : {1e300, 1e-300, 1.7e308, 4.9e-324 * (1ULL << 40)}) {
    SCOPED_TRACE(scale);
    const auto soup = make_soup({{scale, 0, 0}, {0, scale, 0}, {0, 0, scale}}, {{0, 1, 2}});
    const auto r = mesh::repair(soup);
    EXPECT_EQ(r.mesh.num_faces(), 1U);
    EXPECT_TRUE(r.report.input.is_clean());
    EXPECT_TRUE(r.report.warnings.empty());
    // A sliver is still a sliver at that scale.
    const auto sliver =
        make_soup({{scale, 0, 0}, {0, scale, 0}, {0, 0, scale}, {scale / 2, scale / 2, 0}},
                  {{0, 1, 2}, {0, 3, 1}});
    EXPECT_EQ(mesh::repair(sliver).report.input.zero_area_faces, 1U);
  }
  // Coordinates of both signs near the largest double: the box's diagonal is beyond it.
  const double big = 1.7e308;
  const auto wide =
      make_soup({{-big, -big, 0}, {big, -big, 0}, {big, big, 0}, {-big, big, 0}}, {{0, 1, 2, 3}});
  const auto r = mesh::repair(wide);
  EXPECT_EQ(r.mesh.num_faces(), 2U);
  EXPECT_EQ(r.report.polygons_triangulated_as_fans, 0U);
  mesh::RepairOptions weld;
  weld.weld_vertices = true;
  weld.weld_tolerance = 1e-6;
  EXPECT_EQ(mesh::repair(wide, weld).report.vertices_welded, 0U);
}

// A far unreferenced vertex and a tiny weld distance: cell coordinates beyond 64 bits.
TEST(Repair, WeldingCopesWithFarVertices) {
  auto p = kSquare;
  p.push_back({1e300, -1e300, 0});
  p.push_back({1e300, -1e300, 0});
  mesh::RepairOptions weld;
  weld.weld_vertices = true;
  weld.weld_tolerance = 1e-9;
  const auto r = mesh::repair(make_soup(p, {{0, 1, 2}, {0, 2, 3}}), weld);
  EXPECT_EQ(r.report.vertices_welded, 1U);
  EXPECT_EQ(r.mesh.num_faces(), 2U);
}

// Ear clipping finds no ear in a bow-tie: it becomes a fan, and that is said.
TEST(Repair, SelfIntersectingPolygonsAreCountedAndWarnedAbout) {
  const auto soup = make_soup(
      {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0}},
      {{0, 1, 2, 3}, {4, 5, 6, 7}});
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.input.polygons, 2U);
  EXPECT_EQ(r.report.polygons_triangulated_as_fans, 1U);
  EXPECT_EQ(r.report.warnings,
            (std::vector<std::string>{
                "4 triangles made from polygons",
                "1 self-intersecting or degenerate polygons triangulated as fans"}));
}

TEST(Repair, ReaderWarningsComeFirst) {
  auto soup = make_soup(kSquare, {{0, 1, 2, 3}});
  soup.warnings = {"1 line with an unknown keyword skipped: line 3 ('vx')"};
  const auto r = mesh::repair(soup);
  EXPECT_EQ(r.report.read_warnings, soup.warnings);
  EXPECT_EQ(r.report.warnings,
            (std::vector<std::string>{soup.warnings[0], "2 triangles made from polygons"}));
}

// --strict rejects every change to the surface, naming the first face concerned, and allows what
// changes nothing of it.
TEST(Repair, StrictRejectsEveryChangeToTheSurface) {
  mesh::RepairOptions strict;
  strict.strict = true;
  strict.source = "s.obj";
  auto p = kSquare;
  p.push_back({0.5, 0, 0});
  EXPECT_EQ(
      repair_error(make_soup(p, {{0, 1, 2}, {0, 2, 2}}), strict),
      "s.obj: face 1: triangle (0, 2, 2) repeats a vertex (degenerate; rejected by --strict)");
  EXPECT_EQ(repair_error(make_soup(p, {{0, 1, 2}, {0, 4, 1}}), strict),
            "s.obj: face 1: triangle (0, 4, 1) has zero area (degenerate; rejected by --strict)");
  EXPECT_EQ(repair_error(make_soup(p, {{0, 1, 2}, {0, 2, 3}, {2, 0, 1}}), strict),
            "s.obj: face 2: triangle (2, 0, 1) repeats face 0 (duplicate; rejected by --strict)");
  EXPECT_EQ(repair_error(make_soup(p, {{0, 1, 2}, {0, 3, 2}}), strict),
            "s.obj: face 1: its orientation disagrees with the rest of its component and would "
            "be flipped (rejected by --strict)");
  EXPECT_EQ(
      repair_error(make_soup({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2, 3}}), strict),
      "s.obj: face 0: the polygon is self-intersecting or degenerate: only a fan of "
      "overlapping triangles covers it (rejected by --strict)");
  // Allowed: polygons, unreferenced vertices, the welding asked for.
  const auto ok = mesh::repair(make_soup(p, {{0, 1, 2, 3}}), strict);
  EXPECT_EQ(ok.mesh.num_faces(), 2U);
  EXPECT_EQ(ok.report.unreferenced_vertices_removed, 1U);
  strict.weld_vertices = true;
  const auto welded =
      mesh::repair(make_soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                             {{0, 1, 2}, {3, 4, 5}}),
                   strict);
  EXPECT_EQ(welded.report.vertices_welded, 2U);
  // The same defects without strict are repaired (validate() never rejects).
  EXPECT_EQ(mesh::validate(make_soup(p, {{0, 1, 2}, {0, 3, 2}}), strict).inconsistent_edges, 1U);
}

TEST(Repair, ValidateFindsWithoutChanging) {
  const auto soup = make_soup(kSquare, {{0, 1, 2}, {0, 2, 3}, {0, 2, 3}});
  const auto found = mesh::validate(soup);
  EXPECT_EQ(found.duplicate_faces, 1U);
  EXPECT_FALSE(found.is_clean());
  EXPECT_EQ(soup.num_faces(), 3U);
}

}  // namespace
}  // namespace rectatlas
