// The quad mesh of an atlas (pde/quad_mesh.h): one vertex per surface sample, watertight and
// manifold with the input's topology, quads everywhere but the paper's n-gons, and the stride.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/mesh/topology.h>
#include <rectatlas/pde/quad_mesh.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "helpers.h"

namespace rectatlas {
namespace {

struct Case {
  std::string name;
  Mesh (*make)();
};

Mesh cube_mesh() { return shapes::cube(6); }
Mesh sphere_mesh() { return shapes::sphere(48, 24); }
Mesh cylinder_mesh() { return shapes::cylinder(48, 16, 1.0, 2.0); }
Mesh torus_mesh() { return shapes::torus(48, 24, 1.0, 0.4); }
Mesh creature_mesh() { return shapes::make_shape(shapes::Shape::kCreature, 20000); }
Mesh terrain_mesh() { return shapes::make_shape(shapes::Shape::kTerrain, 20000); }
Mesh bumpy_torus_mesh() { return shapes::make_shape(shapes::Shape::kTorus, 20000); }
Mesh read(const char* file) {
  return io::read_mesh(std::string(RECTATLAS_SHARED_MESHES) + "/" + file).mesh;
}
Mesh spot() { return read("spot.obj"); }
Mesh fandisk() { return read("fandisk.obj"); }
Mesh bunny() { return read("stanford-bunny.obj"); }
Mesh feline() { return read("feline.obj"); }
Mesh demosthenes() { return read("demosthenes-low-res.obj"); }

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class QuadMesh : public testing::TestWithParam<Case> {};

// The polygon mesh as a half-edge mesh: from_triangles() rejects a non-manifold or inconsistently
// oriented mesh, and topology() counts genus and boundary loops as `rectatlas info` does.
mesh::Topology topology_of(const PolygonMesh& q) {
  TriangulatedPolygons t = triangulate(q);
  const Mesh m = Mesh::from_triangles(std::move(t.positions), t.triangles);
  return mesh::topology(m);
}

std::size_t duplicate_positions(std::vector<Eigen::Vector3d> p) {
  const auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(p.begin(), p.end(), less);
  std::size_t same = 0;
  for (std::size_t n = 1; n < p.size(); ++n) same += p[n] == p[n - 1] ? 1 : 0;
  return same;
}

TEST_P(QuadMesh, WatertightWithTheInputsTopology) {
  // The larger shared meshes take seconds to make into atlases under the sanitizers.
  const std::string name = GetParam().name;
  if (RECTATLAS_TEST_ASAN && (name == "bunny" || name == "feline" || name == "demosthenes"))
    GTEST_SKIP() << "release build only";
  const Mesh input = GetParam().make();
  AtlasOptions o;
  o.chart.resolution = RECTATLAS_TEST_ASAN ? 96 : 256;
  const AtlasResult made = make_atlas(input, o);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  const pde::TexelTopology& t = g.topology;
  const mesh::Topology want = mesh::topology(input);

  // Split n-gons: every sample one vertex, at its own position, and every face a quad.
  pde::QuadMeshOptions split;
  split.split_ngons = true;
  const pde::QuadMeshResult quads = pde::quad_mesh(g, g.positions, split);
  EXPECT_EQ(quads.mesh.num_vertices(), t.num_samples());
  EXPECT_EQ(duplicate_positions(quads.mesh.positions), 0u);
  EXPECT_EQ(quads.faces_by_size, (std::map<std::size_t, std::size_t>{{4, quads.mesh.num_faces()}}));
  std::size_t cells = 0;
  for (const auto& r : t.rectangles) cells += static_cast<std::size_t>(r.width * r.height);
  EXPECT_EQ(quads.mesh.num_faces(), cells);
  const mesh::Topology got = topology_of(quads.mesh);
  EXPECT_EQ(got.genus, want.genus);
  EXPECT_EQ(got.boundary_loops, want.boundary_loops);
  EXPECT_EQ(got.components.size(), want.components.size());
  EXPECT_EQ(got.isolated_vertices, 0u);

  // The paper's n-gons: each interior extraordinary sample's cells one face of 2·valence
  // vertices (the samples around it), the sample itself no vertex.
  const pde::QuadMeshResult ngons = pde::quad_mesh(g, g.positions);
  std::multiset<std::size_t> want_sizes;
  std::size_t centres = 0;
  for (const pde::CornerStar& s : t.stars)
    if (s.extraordinary && !s.boundary) {
      ++centres;
      want_sizes.insert(2 * static_cast<std::size_t>(s.valence));
    }
  EXPECT_EQ(ngons.mesh.num_vertices(), t.num_samples() - centres);
  std::multiset<std::size_t> sizes;
  for (std::size_t f = 0; f < ngons.mesh.num_faces(); ++f)
    if (ngons.face_chart[f] == kInvalidIndex) {
      sizes.insert(ngons.mesh.face_size(f));
    } else {
      EXPECT_EQ(ngons.mesh.face_size(f), 4u);
    }
  EXPECT_EQ(sizes.size(), centres - ngons.ngons_joined);
  if (ngons.ngons_joined == 0) {
    EXPECT_EQ(sizes, want_sizes);
  }
  std::size_t by_valence = 0;
  for (const auto& [valence, count] : ngons.ngons_by_valence) by_valence += count;
  EXPECT_EQ(by_valence, centres);
  const mesh::Topology got_ngons = topology_of(ngons.mesh);
  EXPECT_EQ(got_ngons.genus, want.genus);
  EXPECT_EQ(got_ngons.boundary_loops, want.boundary_loops);

  // The texel of every quad corner is the sample the corner's vertex is.
  for (std::size_t f = 0; f < quads.mesh.num_faces(); ++f)
    for (std::uint32_t c = quads.mesh.face_start[f]; c < quads.mesh.face_start[f + 1]; ++c) {
      const auto [i, j] = quads.corner_texel[c];
      ASSERT_EQ(t.sample_of_local[t.local(quads.face_chart[f], i, j)],
                quads.sample_of_vertex[quads.mesh.face_vertices[c]]);
    }
}

const Case kCases[] = {{"cube", cube_mesh},         {"sphere", sphere_mesh},
                       {"cylinder", cylinder_mesh}, {"torus", torus_mesh},
                       {"creature", creature_mesh}, {"terrain", terrain_mesh},
                       {"bumpy_torus", bumpy_torus_mesh}, {"spot", spot},
                       {"fandisk", fandisk},        {"bunny", bunny},
                       {"feline", feline},          {"demosthenes", demosthenes}};
INSTANTIATE_TEST_SUITE_P(Shapes, QuadMesh, testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

TEST(QuadMeshStride, CoarseAndStillWatertight) {
  const Mesh input = shapes::torus(48, 24, 1.0, 0.4);
  AtlasOptions o;
  o.chart.resolution = 256;
  const AtlasResult made = make_atlas(input, o);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  const pde::TexelTopology& t = g.topology;
  for (const int stride : {2, 4}) {
    pde::QuadMeshOptions opt;
    opt.stride = stride;
    opt.split_ngons = true;
    const pde::QuadMeshResult q = pde::quad_mesh(g, g.positions, opt);
    EXPECT_LT(q.mesh.num_vertices(), t.num_samples());
    // The charts kept whole are exactly those whose sizes are not multiples of the stride.
    std::vector<Index> want;
    for (Index k = 0; k < t.num_charts(); ++k)
      if (t.rectangles[k].width % stride != 0 || t.rectangles[k].height % stride != 0)
        want.push_back(k);
    EXPECT_EQ(q.charts_not_strided, want);
    // A strided chart's faces are its coarse cells: their count falls by stride².
    std::vector<std::size_t> faces_of(t.num_charts(), 0);
    for (const Index k : q.face_chart) ++faces_of[k];
    for (Index k = 0; k < t.num_charts(); ++k) {
      if (std::find(want.begin(), want.end(), k) != want.end()) continue;
      const auto cells = static_cast<std::size_t>(t.rectangles[k].width * t.rectangles[k].height);
      EXPECT_GE(faces_of[k], cells / static_cast<std::size_t>(stride * stride));
    }
    const mesh::Topology got = topology_of(q.mesh);
    EXPECT_EQ(got.genus, 1);
    EXPECT_EQ(got.boundary_loops, 0u);
    EXPECT_EQ(duplicate_positions(q.mesh.positions), 0u);
  }
}

TEST(QuadMeshStride, BadOptionsAreRefused) {
  AtlasOptions o;
  o.chart.resolution = 64;
  const AtlasResult made = make_atlas(shapes::cube(2), o);
  const pde::ChartGrids g = pde::make_chart_grids(made.charts, made.atlas);
  pde::QuadMeshOptions opt;
  opt.stride = 0;
  test::expect_usage_error([&] { pde::quad_mesh(g, g.positions, opt); }, "quad mesh: stride must be in 1 … 1024 (got 0)");
  o.chart.resolution = 32;
  const AtlasResult coarse = make_atlas(shapes::cube(2), o);
  const pde::ChartGrids other = pde::make_chart_grids(coarse.charts, coarse.atlas);
  test::expect_usage_error([&] { pde::quad_mesh(g, other.positions); }, "quad mesh: the positions are not a field of these chart grids");
}

}  // namespace
}  // namespace rectatlas
