// The CLI's `cluster` command: its three output files and their agreement, and its exit codes
// (0 success, 2 usage error, 3 bad input).

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::read_all;
using test::run_cli;
using test::shell_quote;

//! A fresh empty folder under the system temp folder, removed with the fixture.
class CliCluster : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::scratch_dir(std::string("cli_cluster_") + info->name());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

const std::string kSpot = std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj";
const std::string kBunny = std::string(RECTATLAS_SHARED_MESHES) + "/stanford-bunny.obj";

TEST_F(CliCluster, WritesConsistentOutputs) {
  ASSERT_TRUE(fs::exists(kSpot)) << kSpot;
  const fs::path out = dir_ / "out";  // does not exist yet: the command creates it
  const CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(out));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"clusters.obj", "clusters.json", "charts.png"})
    ASSERT_TRUE(fs::is_regular_file(out / name)) << name;

  // clusters.json: one entry per cluster, totals agreeing.
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(read_all(out / "clusters.json")));
  EXPECT_EQ(j.at("format"), "rectatlas-clusters");
  const std::size_t clusters = j.at("totals").at("clusters").get<std::size_t>();
  ASSERT_TRUE(j.at("clusters").is_array());
  EXPECT_EQ(j.at("clusters").size(), clusters);
  EXPECT_GT(clusters, 0U);
  EXPECT_EQ(j.at("totals").at("faces").get<std::size_t>(), 5856U);  // spot: 5856 triangles
  std::size_t listed_faces = 0;
  for (const auto& c : j.at("clusters")) {
    listed_faces += c.at("faces").get<std::size_t>();
    EXPECT_GT(c.at("rectangularity").get<double>(), 0.0);
    EXPECT_LE(c.at("rectangularity").get<double>(), 1.0);
  }
  EXPECT_EQ(listed_faces, 5856U);
  EXPECT_LT(j.at("totals").at("unassigned_fraction_before_final").get<double>(), 0.05);

  // clusters.obj: one `g chart_<k>` group per cluster, every face in a group.
  std::ifstream obj(out / "clusters.obj");
  std::string line;
  std::size_t groups = 0, faces = 0, faces_before_group = 0;
  while (std::getline(obj, line)) {
    if (line.rfind("g chart_", 0) == 0) ++groups;
    if (line.rfind("f ", 0) == 0) {
      ++faces;
      if (groups == 0) ++faces_before_group;
    }
  }
  EXPECT_EQ(groups, clusters);
  EXPECT_EQ(faces, 5856U);
  EXPECT_EQ(faces_before_group, 0U);

  // charts.png: a PNG.
  const std::string png = read_all(out / "charts.png");
  ASSERT_GE(png.size(), 8U);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(CliCluster, NoStraightenKeepsTheGrownBorders) {
  // Spot's default clustering replaces 78 borders by shortest paths; --no-straighten none, and
  // clusters.json says which was asked.
  ASSERT_TRUE(fs::exists(kSpot)) << kSpot;
  for (const bool straighten : {true, false}) {
    const fs::path out = dir_ / (straighten ? "default" : "kept");
    const CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(out) +
                               (straighten ? "" : " --no-straighten"));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json j = nlohmann::json::parse(read_all(out / "clusters.json"));
    EXPECT_EQ(j.at("options").at("straighten_borders").get<bool>(), straighten);
    const auto borders = j.at("totals").at("borders_straightened").get<std::size_t>();
    const auto faces = j.at("totals").at("faces_straightened").get<std::size_t>();
    if (straighten) {
      EXPECT_GT(borders, 20U);
      EXPECT_GE(faces, borders);
    } else {
      EXPECT_EQ(borders, 0U);
      EXPECT_EQ(faces, 0U);
    }
  }
}

TEST_F(CliCluster, RetrySmoothnessAngleReachesTheRetry) {
  // --retry-smoothness-angle 80 (the iterations' angle) leaves more of spot to the final growth
  // than the default 30; clusters.json says which was asked; out of range exits 2.
  ASSERT_TRUE(fs::exists(kSpot)) << kSpot;
  std::size_t final_faces[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const fs::path out = dir_ / (i == 0 ? "default" : "strict");
    const CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(out) +
                               (i == 0 ? "" : " --retry-smoothness-angle 80"));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json j = nlohmann::json::parse(read_all(out / "clusters.json"));
    EXPECT_EQ(j.at("options").at("retry_smoothness_angle").get<double>(), i == 0 ? 30.0 : 80.0);
    final_faces[i] = j.at("totals").at("faces_in_final_growth").get<std::size_t>();
  }
  EXPECT_LT(final_faces[0], final_faces[1]);
  const CliRun bad = run_cli("-q cluster " + shell_quote(kSpot) + " -o " +
                             shell_quote(dir_ / "bad") + " --retry-smoothness-angle 200");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

TEST_F(CliCluster, TriangleSoupIsFlaggedAndWeldJoinsIt) {
  // A 4 x 4 grid written as a soup: every triangle has its own three vertices, so without
  // welding each face is a component (and a chart). The run says so; --weld 0 merges them.
  const fs::path soup = dir_ / "soup.obj";
  {
    std::ofstream f(soup);
    int v = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const auto corner = [&](int a, int b) { f << "v " << i + a << ' ' << j + b << " 0\n"; };
        corner(0, 0), corner(1, 0), corner(1, 1);
        f << "f " << v + 1 << ' ' << v + 2 << ' ' << v + 3 << '\n';
        corner(0, 0), corner(1, 1), corner(0, 1);
        f << "f " << v + 4 << ' ' << v + 5 << ' ' << v + 6 << '\n';
        v += 6;
      }
  }
  const CliRun loose =
      run_cli("-q cluster " + shell_quote(soup) + " -o " + shell_quote(dir_ / "a"));
  ASSERT_EQ(loose.exit_code, 0) << loose.output;
  EXPECT_NE(loose.output.find("32 components for 32 faces"), std::string::npos) << loose.output;
  const nlohmann::json a = nlohmann::json::parse(read_all(dir_ / "a" / "clusters.json"));
  EXPECT_EQ(a.at("input").at("components").get<std::size_t>(), 32U);
  const CliRun welded =
      run_cli("-q cluster " + shell_quote(soup) + " -o " + shell_quote(dir_ / "b") + " --weld 0");
  ASSERT_EQ(welded.exit_code, 0) << welded.output;
  EXPECT_EQ(welded.output.find("components for"), std::string::npos) << welded.output;
  const nlohmann::json b = nlohmann::json::parse(read_all(dir_ / "b" / "clusters.json"));
  EXPECT_EQ(b.at("input").at("components").get<std::size_t>(), 1U);
  EXPECT_EQ(b.at("input").at("repairs").at("vertices_welded").get<std::size_t>(), 96U - 25U);
  EXPECT_EQ(a.at("totals").at("clusters").get<std::size_t>(), 32U);
  EXPECT_LE(b.at("totals").at("clusters").get<std::size_t>(), 2U);
  const CliRun bad =
      run_cli("-q cluster " + shell_quote(soup) + " -o " + shell_quote(dir_ / "c") + " --weld 2");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

TEST_F(CliCluster, SplitGrowthIsTheSameOnAnyThreadCount) {
  // The bunny (69K faces) reaches 32 clusters, so its iterations grow in two halves: one thread
  // or two, the same clusters.obj; --no-split-growth gives other clusters, and clusters.json
  // says which was asked.
  ASSERT_TRUE(fs::exists(kBunny)) << kBunny;
  std::string first;
  int run_index = 0;
  for (const char* flags : {" --threads 1", " --threads 2", " --no-split-growth"}) {
    const fs::path out = dir_ / ("run" + std::to_string(run_index++));
    const CliRun run =
        run_cli("-q cluster " + shell_quote(kBunny) + " -o " + shell_quote(out) + flags);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json j = nlohmann::json::parse(read_all(out / "clusters.json"));
    const bool split = std::string(flags) != " --no-split-growth";
    EXPECT_EQ(j.at("options").at("split_growth").get<bool>(), split);
    const std::string obj = read_all(out / "clusters.obj");
    if (first.empty()) {
      first = obj;
      EXPECT_GE(j.at("totals").at("clusters").get<std::size_t>(), 32U);
    } else if (split) {
      EXPECT_EQ(obj, first) << flags;
    } else {
      EXPECT_NE(obj, first);
    }
  }
}

TEST_F(CliCluster, BadInputExitsThree) {
  const std::string bad = RECTATLAS_TEST_DATA "/bad/nan_coordinate.obj";
  ASSERT_TRUE(fs::exists(bad)) << bad;
  const CliRun run = run_cli("-q cluster " + shell_quote(bad) + " -o " + shell_quote(dir_ / "out"));
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("rectatlas: error: "), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "clusters.json"));
}

TEST_F(CliCluster, MissingOutputFolderExitsTwo) {
  const CliRun run = run_cli("-q cluster " + shell_quote(kSpot));
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

TEST_F(CliCluster, RefineTakesANumberOnly) {
  // `auto` is atlas's default: cluster cannot compare two atlases, so it asks for R.
  for (const char* bad : {"auto", "-1", "abc"}) {
    const CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " +
                               shell_quote(dir_ / "out") + " --refine " + bad);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(
        run.output.find("expected a number in [0, 100] (auto is atlas's), got " + std::string(bad)),
        std::string::npos)
        << run.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliCluster, OutputFolderIsAFileExitsTwo) {
  const fs::path file = dir_ / "a-file";
  std::ofstream(file) << "not a folder\n";
  const CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(file));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(read_all(file), "not a folder\n");  // left alone
}

// An existing folder is never silently mixed with an earlier run's outputs.
TEST_F(CliCluster, NonEmptyOutputFolderNeedsOverwrite) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine\n";
  std::ofstream(out / "mesh.obj") << "# an atlas from an earlier run\n";
  fs::create_directories(out / ".rectatlas-run-killed");
  std::ofstream(out / ".rectatlas-run-killed" / "atlas.json") << "{}\n";
  CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(out));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("is not empty"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("--overwrite"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out / "clusters.json"));
  EXPECT_TRUE(fs::exists(out / "mesh.obj"));

  run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(out) + " --overwrite");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(out / "clusters.json"));
  EXPECT_FALSE(fs::exists(out / "mesh.obj")) << "a stale output of another command stays behind";
  EXPECT_FALSE(fs::exists(out / ".rectatlas-run-killed")) << "a killed run's working folder";
  EXPECT_EQ(read_all(out / "notes.txt"), "mine\n") << "a file rectatlas did not write is touched";
  EXPECT_NE(run.output.find("notes.txt"), std::string::npos) << "the foreign file is not named";
}

// The input may sit in the output folder, but --overwrite must never replace or remove it.
TEST_F(CliCluster, OverwriteNeverTouchesTheInput) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  fs::copy_file(kSpot, out / "mesh.obj");
  const std::string before = read_all(out / "mesh.obj");
  CliRun run = run_cli("-q cluster " + shell_quote(out / "mesh.obj") + " -o " + shell_quote(out) +
                       " --overwrite");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("choose another output folder"), std::string::npos) << run.output;
  EXPECT_EQ(read_all(out / "mesh.obj"), before);
  // Under another name it is a foreign file: kept, and the run goes ahead.
  fs::rename(out / "mesh.obj", out / "spot.obj");
  run = run_cli("-q cluster " + shell_quote(out / "spot.obj") + " -o " + shell_quote(out) +
                " --overwrite");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(read_all(out / "spot.obj"), before);
  EXPECT_TRUE(fs::exists(out / "clusters.json"));
}

// A run that fails leaves the folder as it was: no half-replaced outputs, no working folder.
TEST_F(CliCluster, FailedRunLeavesTheFolderAlone) {
  const fs::path out = dir_ / "out";
  CliRun run = run_cli("-q cluster " + shell_quote(kSpot) + " -o " + shell_quote(out));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string before = read_all(out / "clusters.json");
  const std::string bad = RECTATLAS_TEST_DATA "/bad/nan_coordinate.obj";
  run = run_cli("-q cluster " + shell_quote(bad) + " -o " + shell_quote(out) + " --overwrite");
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_EQ(read_all(out / "clusters.json"), before);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    ++entries;
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(std::string_view(name).starts_with(".rectatlas")) << name;
  }
  EXPECT_EQ(entries, 3U) << "clusters.obj, clusters.json and charts.png";
}

}  // namespace
}  // namespace rectatlas
