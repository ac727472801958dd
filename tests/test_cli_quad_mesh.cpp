// `rectatlas quad-mesh`: the output contract (quads.obj and quads.ply read back as the same
// watertight mesh with the input's topology, preview.png, subdivided.obj with --subdivide,
// report.json) and its usage errors.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/topology.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

const std::string kSpot = std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj";

// The n-gons and the all-quad mesh, read back through the reader's triangulation and repair.
class CliQuadMesh : public testing::TestWithParam<const char*> {};

TEST_P(CliQuadMesh, WritesTheOutputContract) {
  const fs::path dir = test::scratch_dir("cli_quad_mesh");
  const test::CliRun run = test::run_cli("quad-mesh '" + kSpot + "' -o '" + dir.string() +
                                         "' --overwrite --subdivide 1 --limit -q " + GetParam());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* f :
       {"quads.obj", "quads.ply", "preview.png", "subdivided.obj", "subdivided.png", "report.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const nlohmann::json r = nlohmann::json::parse(test::read_all(dir / "report.json"));
  const auto& q = r["quad_mesh"];
  EXPECT_EQ(q["genus"], 0);
  EXPECT_EQ(q["boundary_loops"], 0);
  EXPECT_EQ(q["euler_characteristic"], 2);
  EXPECT_EQ(r["subdivided"]["topology"]["genus"], 0);

  // Both files read back (through repair, as `rectatlas info` reads them) as one closed
  // genus-0 surface with the report's vertices, and no vertex twice.
  for (const char* f : {"quads.obj", "quads.ply"}) {
    const mesh::RepairResult back = io::read_mesh((dir / f).string());
    EXPECT_EQ(back.report.vertices_welded, 0u) << f;
    EXPECT_EQ(back.report.input.nonmanifold_edges, 0u) << f;
    EXPECT_EQ(back.report.input.polygons, q["faces"].get<std::size_t>()) << f;
    EXPECT_EQ(back.report.faces_removed, 0u) << f;
    EXPECT_EQ(back.mesh.num_vertices(), q["vertices"].get<std::size_t>()) << f;
    const mesh::Topology t = mesh::topology(back.mesh);
    EXPECT_EQ(t.genus, 0) << f;
    EXPECT_EQ(t.boundary_loops, 0u) << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, CliQuadMesh,
                         testing::Values("--resolution 256",
                                         "--resolution 64 --triangulate-ngons"));

TEST(CliQuadMeshUsage, BadOptionsAreUsageErrors) {
  const fs::path dir = test::scratch_dir("cli_quad_mesh_bad");
  const test::CliRun limit = test::run_cli("quad-mesh '" + kSpot + "' -o '" + dir.string() +
                                           "' --overwrite --resolution 64 --limit -q");
  EXPECT_EQ(limit.exit_code, 2) << limit.output;
  EXPECT_NE(limit.output.find("--limit: needs --subdivide L"), std::string::npos) << limit.output;
  const test::CliRun stride = test::run_cli("quad-mesh '" + kSpot + "' -o '" + dir.string() +
                                            "' --overwrite --stride 0 -q");
  EXPECT_EQ(stride.exit_code, 2) << stride.output;
}

}  // namespace
}  // namespace rectatlas
