// `rectatlas fluid`: the output contract (frames, the animation, the dye and velocity EXRs,
// report.json and its keys), jets from --jet and --forces, and bad forces refused with the
// right exit code and message.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.h"
#include "exr_reader.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

const std::string kSpot = std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj";

TEST(CliFluid, WritesTheOutputContract) {
  const fs::path dir = test::scratch_dir("cli_fluid");
  const test::CliRun run = test::run_cli("fluid '" + kSpot + "' -o '" + dir.string() +
                                         "' --overwrite --resolution 64 --steps 30 --frames 5 -q");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* f : {"frame_000.png", "frame_004.png", "animation.webp", "dye.exr",
                        "velocity.exr", "report.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "frame_005.png"));
  std::ifstream webp(dir / "animation.webp", std::ios::binary);
  std::string head(12, '\0');
  webp.read(head.data(), 12);
  EXPECT_EQ(head.substr(0, 4), "RIFF");
  EXPECT_EQ(head.substr(8, 4), "WEBP");

  const nlohmann::json r = nlohmann::json::parse(test::read_all(dir / "report.json"));
  EXPECT_EQ(r["steps"], 30);
  EXPECT_GT(r["steps_per_second"].get<double>(), 0.0);
  EXPECT_GT(r["divergence_before"].get<double>(), 0.0);
  EXPECT_GE(r["divergence_after"].get<double>(), 0.0);
  EXPECT_LE(r["divergence_after"].get<double>(), 1e-2 * r["divergence_before"].get<double>());
  ASSERT_EQ(r["kinetic_energy"].size(), 5u);
  EXPECT_GT(r["kinetic_energy"][4].get<double>(), 0.0);  // the default jets move the fluid
  EXPECT_EQ(r["frame_steps"].back(), 30);
  EXPECT_EQ(r["dyes"], 3);
  EXPECT_TRUE(r["default_jets"].get<bool>());
  for (const char* stage : {"reconstruct", "advect_dye", "viscosity", "advect_velocity", "forces",
                            "projection", "total"})
    EXPECT_TRUE(r["seconds"].contains(stage)) << stage;

  const test::Exr dye = test::load_exr(dir / "dye.exr");
  EXPECT_EQ(dye.width, r["atlas"]["width"].get<int>());
  EXPECT_EQ(dye.height, r["atlas"]["height"].get<int>());
}

TEST(CliFluid, JetsFromTheCommandLineAndAFile) {
  const fs::path dir = test::scratch_dir("cli_fluid_jets");
  const fs::path forces = dir.parent_path() / "cli_fluid_forces.json";
  {
    std::ofstream f(forces);
    f << R"({"jets": [{"vertex": 10, "direction": [0, 1, 0], "strength": 4, "radius": 0.1,
             "dye": 1, "end": 0.3}], "initial_speed": 0.05})";
  }
  const test::CliRun run = test::run_cli(
      "fluid '" + kSpot + "' -o '" + dir.string() + "' --overwrite --resolution 64 --steps 20 " +
      "--frames 2 --viscosity 0.0001 -q --forces '" + forces.string() +
      "' --jet '0.1,0.2,0.3,1,0,0,3,0.05,0,1,0'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json r = nlohmann::json::parse(test::read_all(dir / "report.json"));
  EXPECT_EQ(r["jets"].size(), 2u);
  EXPECT_FALSE(r["default_jets"].get<bool>());
  EXPECT_EQ(r["dyes"], 2);
  EXPECT_GT(r["initial_speed"].get<double>(), 0.0);
  EXPECT_NEAR(r["jets"][1]["position"][2].get<double>(), 0.3, 1e-12);
}

TEST(CliFluid, BadForcesAreRefused) {
  const fs::path dir = test::scratch_dir("cli_fluid_bad");
  // A cube of 12 triangles: the errors come after the atlas is made (a vertex's range needs the
  // mesh), so a small one keeps the test quick under ASan.
  const fs::path cube = dir.parent_path() / "cli_fluid_cube.obj";
  {
    std::ofstream f(cube);
    f << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
         "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  }
  const auto run = [&](const std::string& extra) {
    return test::run_cli("fluid '" + cube.string() + "' -o '" + dir.string() +
                         "' --overwrite --resolution 32 --steps 2 -q " + extra);
  };
  const test::CliRun jet = run("--frames 1 --jet '1,2,3'");
  EXPECT_EQ(jet.exit_code, 2) << jet.output;
  EXPECT_NE(jet.output.find("expected x,y,z (or vN),dx,dy,dz"), std::string::npos) << jet.output;
  const test::CliRun vertex = run("--frames 1 --jet 'v99999999,1,0,0'");
  EXPECT_EQ(vertex.exit_code, 2) << vertex.output;
  EXPECT_NE(vertex.output.find("vertex 99999999 does not exist"), std::string::npos)
      << vertex.output;
  const fs::path bad = dir.parent_path() / "cli_fluid_bad.json";
  {
    std::ofstream f(bad);
    f << R"({"jets": [{"position": [0, 0], "direction": [1, 0, 0]}]})";
  }
  const test::CliRun file = run("--frames 1 --forces '" + bad.string() + "'");
  EXPECT_EQ(file.exit_code, 3) << file.output;
  EXPECT_NE(file.output.find("jet 0: \"position\" needs 3 numbers"), std::string::npos)
      << file.output;
  const test::CliRun frames = run("--frames 5");
  EXPECT_EQ(frames.exit_code, 2) << frames.output;
  EXPECT_NE(frames.output.find("--frames 5 is more than --steps 2"), std::string::npos)
      << frames.output;
}

}  // namespace
}  // namespace rectatlas
