// `rectatlas geodesics`: the output contract (distance.ply with the input's vertices in its order
// and 0 at the sources, distance.exr, isolines.png, path.obj, report.json) and its usage errors.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

struct Ply {
  std::size_t vertices = 0, faces = 0;
  std::vector<float> distance;
};

// distance.ply as the command writes it: binary little endian, float x y z distance.
Ply read_distance_ply(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  Ply ply;
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string a, b;
    std::size_t n = 0;
    words >> a >> b >> n;
    if (a == "element" && b == "vertex") ply.vertices = n;
    if (a == "element" && b == "face") ply.faces = n;
  }
  std::vector<float> v(ply.vertices * 4);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
  EXPECT_TRUE(in.good());
  for (std::size_t i = 0; i < ply.vertices; ++i) ply.distance.push_back(v[4 * i + 3]);
  return ply;
}

const std::string kSpot = std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj";

TEST(CliGeodesics, WritesTheOutputContract) {
  const fs::path dir = test::scratch_dir("cli_geodesics");
  const test::CliRun run = test::run_cli("geodesics '" + kSpot + "' -o '" + dir.string() +
                                         "' --overwrite --resolution 128 --source 5,100 "
                                         "--path-to 2000 -q");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* f : {"distance.ply", "distance.exr", "isolines.png", "path.obj", "report.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const Ply ply = read_distance_ply(dir / "distance.ply");
  EXPECT_EQ(ply.vertices, 2930U);
  EXPECT_EQ(ply.faces, 5856U);
  ASSERT_EQ(ply.distance.size(), 2930U);
  EXPECT_EQ(ply.distance[5], 0.0F);
  EXPECT_EQ(ply.distance[100], 0.0F);
  std::size_t positive = 0;
  for (float d : ply.distance) positive += d > 0.0F && std::isfinite(d);
  EXPECT_EQ(positive, 2928U);
  std::ifstream report_file(dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  EXPECT_EQ(report["sources"], nlohmann::json::array({5, 100}));
  EXPECT_GT(report["samples"].get<std::size_t>(), 10000U);
  EXPECT_TRUE(report["path"]["reached_source"].get<bool>());
  // The path is about as long as the distance at its start.
  const double length = report["path"]["length"], there = report["path"]["distance_there"];
  EXPECT_NEAR(length, there, 0.03 * there);
  EXPECT_NEAR(ply.distance[2000], there, 1e-5 * there);
  fs::remove_all(dir);
}

TEST(CliGeodesics, BadSourcesAreUsageErrors) {
  const fs::path dir = test::scratch_dir("cli_geodesics_bad");
  const std::string base =
      "geodesics '" + kSpot + "' -o '" + dir.string() + "' --overwrite --resolution 64 -q ";
  for (const char* args : {"--source 2930", "--source -1", "--source 3 --path-to 5000",
                           "--source 3 --isoline-spacing nan", "--source x"}) {
    SCOPED_TRACE(args);
    const test::CliRun run = test::run_cli(base + args);
    EXPECT_EQ(run.exit_code, 2) << run.output;
  }
  EXPECT_FALSE(fs::exists(dir / "distance.ply"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rectatlas
