// The CLI's global options and figures: -q anywhere on the line, nothing on stderr for a
// --threads beyond the cores, atlas.json's peak memory taking in the whole run, and the demo's
// subdivision.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/geometry.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_process.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

using test::CliProcess;
using test::CliRun;
using test::run_cli;
using test::shell_quote;

//! A scratch folder holding a small torus (1008 faces) that rectatlas's demo wrote.
class CliGlobal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(test::scratch_dir("cli_global"));
    const CliRun demo =
        run_cli("-q demo --shape torus --triangles 1000 -o " + shell_quote(*root_ / "demo"));
    ASSERT_EQ(demo.exit_code, 0) << demo.output;
    mesh_ = new fs::path(*root_ / "demo" / "torus.obj");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete root_;
    delete mesh_;
  }
  fs::path out(const std::string& name) const {
    return *root_ / (::testing::UnitTest::GetInstance()->current_test_info()->name() + name);
  }
  static fs::path* root_;
  static fs::path* mesh_;
};

fs::path* CliGlobal::root_ = nullptr;
fs::path* CliGlobal::mesh_ = nullptr;

TEST_F(CliGlobal, QuietAfterTheCommand) {
  CliRun run = run_cli("atlas " + shell_quote(*mesh_) + " -o " + shell_quote(out("atlas")) + " -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  run = run_cli("cluster " + shell_quote(*mesh_) + " --quiet -o " + shell_quote(out("cluster")));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  run = run_cli("info " + shell_quote(*mesh_) + " -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  run = run_cli("demo --triangles 1000 -o " + shell_quote(out("demo")) + " -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  run = run_cli("-q cluster " + shell_quote(*mesh_) + " -o " + shell_quote(out("before")));
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

// --subdivide gives the same surface with 4^K times the faces (the mesh the demo writes).
TEST_F(CliGlobal, DemoSubdivides) {
  const CliRun run = run_cli("-q demo --shape torus --triangles 1000 --subdivide 1 -o " +
                             shell_quote(out("subdivided")));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Mesh coarse = io::read_mesh(mesh_->string()).mesh;
  const Mesh fine = io::read_mesh((out("subdivided") / "torus.obj").string()).mesh;
  EXPECT_EQ(fine.num_faces(), 4 * coarse.num_faces());
  EXPECT_NEAR(mesh::total_area(fine), mesh::total_area(coarse), 1e-6 * mesh::total_area(coarse));
  EXPECT_EQ(run_cli("-q demo --subdivide 4 -o " + shell_quote(out("bad"))).exit_code, 2);
}

// oneTBB warns on stderr when asked for more threads than it runs; the CLI never asks it to.
// The torus makes no other line on stderr.
TEST_F(CliGlobal, ThreadsBeyondTheCoresPrintNothing) {
  for (const char* command : {"atlas", "cluster"}) {
    const CliRun run = run_cli(std::string("-q ") + command + " " + shell_quote(*mesh_) + " -o " +
                                   shell_quote(out(command)) + " --threads 1024",
                               test::Capture::kStderr);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(run.output, "") << command;
  }
}

// atlas.json is written after the pictures, so its peak memory is the run's: at least nine
// tenths of the kernel's count for the whole process (the rest is writing atlas.json itself).
// Before, it was measured ahead of the pictures: 17 MB of 41.
TEST_F(CliGlobal, PeakMemoryTakesInThePictures) {
  const fs::path dir = out("atlas");
  CliProcess run({"-q", "atlas", mesh_->string(), "-o", dir.string()});
  ASSERT_EQ(run.wait(), 0);
  std::ifstream in(dir / "atlas.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const double reported_mb = j.at("memory").at("peak_rss_mb").get<double>();
  const double measured_mb = static_cast<double>(run.max_rss_kib()) / 1024.0;
  // Under ASan, LeakSanitizer's scan at exit comes on top, after the file was written.
  EXPECT_GE(reported_mb, (RECTATLAS_TEST_ASAN ? 0.6 : 0.9) * measured_mb)
      << "measured " << measured_mb << " MB";
  EXPECT_LE(reported_mb, measured_mb);
  const nlohmann::json& s = j.at("seconds");
  EXPECT_GE(s.at("total").get<double>(), s.at("cluster").get<double>() +
                                             s.at("parameterize").get<double>() +
                                             s.at("pack").get<double>());
}

}  // namespace
}  // namespace rectatlas
