// Every mesh in ../shared/meshes loads, validates and has the statistics its README lists.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

namespace rectatlas {
namespace {

struct Expected {
  const char* file;
  std::size_t vertices;  // in the file
  std::size_t referenced;
  std::size_t faces;
  std::size_t edges;
  std::size_t boundary_loops;
  std::size_t boundary_edges;
  long genus;
  double mean_edge;
  double diagonal;
};

// From ../shared/meshes/README.md.
const Expected kMeshes[] = {
    {"stanford-bunny.obj", 35947, 34834, 69451, 104288, 5, 223, 0, 0.00147, 0.250},
    {"horse.obj", 48485, 48485, 96966, 145449, 0, 0, 0, 0.000977, 0.253},
    {"gargoyle.obj", 50002, 50002, 100000, 150000, 0, 0, 0, 0.995, 198.9},
    {"dragon.obj", 50000, 50000, 100000, 150000, 0, 0, 1, 0.0902, 18.36},
    {"feline.obj", 26291, 26291, 52586, 78879, 0, 0, 2, 0.00754, 1.311},
    {"demosthenes-low-res.obj", 8394, 8394, 16719, 25112, 1, 67, 0, 0.0402, 3.561},
    {"fandisk.obj", 6475, 6475, 12946, 19419, 0, 0, 0, 0.108, 7.616},
    {"spot.obj", 2930, 2930, 5856, 8784, 0, 0, 0, 0.0477, 2.588},
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.file; }

class SharedMesh : public testing::TestWithParam<Expected> {};

TEST_P(SharedMesh, MatchesTheReadme) {
  const Expected& want = GetParam();
  const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/" + want.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " (../shared must sit beside the repo)";
  const mesh::RepairResult r = io::read_mesh(path);
  const Mesh& m = r.mesh;
  EXPECT_EQ(m.check_invariants(), "");

  const mesh::ValidationReport& in = r.report.input;
  EXPECT_EQ(in.vertices, want.vertices);
  EXPECT_EQ(in.referenced_vertices, want.referenced);
  EXPECT_EQ(in.faces, want.faces);
  EXPECT_EQ(in.polygons, 0U);
  EXPECT_EQ(in.nonmanifold_edges, 0U);
  EXPECT_EQ(in.nonmanifold_vertices, 0U);
  EXPECT_EQ(in.inconsistent_edges, 0U);
  EXPECT_EQ(in.repeated_index_faces + in.zero_area_faces + in.duplicate_faces, 0U);
  EXPECT_EQ(r.report.unreferenced_vertices_removed, want.vertices - want.referenced);
  EXPECT_EQ(r.report.faces_flipped, 0U);

  EXPECT_EQ(m.num_vertices(), want.referenced);
  EXPECT_EQ(m.num_faces(), want.faces);
  EXPECT_EQ(m.num_edges(), want.edges);
  const mesh::Topology t = mesh::topology(m);
  EXPECT_EQ(t.components.size(), 1U);
  EXPECT_EQ(t.boundary_loops, want.boundary_loops);
  EXPECT_EQ(t.boundary_edges, want.boundary_edges);
  EXPECT_EQ(t.genus, want.genus);
  // The README rounds to three or four significant digits.
  EXPECT_NEAR(mesh::edge_length_stats(m).mean, want.mean_edge, 0.005 * want.mean_edge);
  EXPECT_NEAR(mesh::bounding_box(m).diagonal(), want.diagonal, 0.005 * want.diagonal);
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedMesh, testing::ValuesIn(kMeshes),
                         [](const testing::TestParamInfo<Expected>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           std::erase(name, '-');
                           return name;
                         });

}  // namespace
}  // namespace rectatlas
