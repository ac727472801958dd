// clusters.json covers the whole `cluster` run, as atlas.json does the `atlas` run: it is
// written last, after charts.png, with the seconds from the start (reading included) and the
// peak memory.

#include <gtest/gtest.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/shapes.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_process.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

class CliClustersJson : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir("cli_clusters_json");
    mesh_ = (dir_ / "torus.obj").string();
    io::write_obj(mesh_, shapes::make_shape(shapes::Shape::kTorus, 1000));
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
  }
  fs::path dir_;
  std::string mesh_;
};

// Before, "total" was the clustering's own and there was no "memory": the file was written
// before charts.png.
TEST_F(CliClustersJson, TimeAndMemoryOfTheWholeRun) {
  const fs::path out = dir_ / "out";
  test::CliProcess run({"-q", "cluster", mesh_, "-o", out.string()});
  ASSERT_EQ(run.wait(), 0);
  const nlohmann::json j = read_json(out / "clusters.json");
  const double reported_mb = j.at("memory").at("peak_rss_mb").get<double>();
  const double measured_mb = static_cast<double>(run.max_rss_kib()) / 1024.0;
  // The rest is writing clusters.json itself.
  // Under ASan, LeakSanitizer's scan at exit comes on top, after the file was written.
  EXPECT_GE(reported_mb, (RECTATLAS_TEST_ASAN ? 0.6 : 0.9) * measured_mb)
      << "measured " << measured_mb << " MB";
  EXPECT_LE(reported_mb, measured_mb);
  const nlohmann::json& s = j.at("seconds");
  const double clustering = s.at("clustering").get<double>();
  EXPECT_GE(clustering, s.at("seeding").get<double>() + s.at("growth").get<double>());
  // Reading the file and drawing charts.png come on top of the clustering.
  EXPECT_GT(s.at("total").get<double>(), clustering);
  EXPECT_GE(fs::last_write_time(out / "clusters.json"), fs::last_write_time(out / "charts.png"));
  EXPECT_EQ(j.at("input").at("faces").get<std::size_t>(), j.at("totals").at("faces"));
}

// `demo` writes clusters.json through the same code: it still does, with the same fields.
TEST_F(CliClustersJson, DemoWritesTheSameFields) {
  const fs::path out = dir_ / "demo";
  const test::CliRun run =
      test::run_cli("-q demo --shape torus --triangles 1000 -o '" + out.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = read_json(out / "clusters.json");
  EXPECT_GT(j.at("memory").at("peak_rss_mb").get<double>(), 0.0);
  EXPECT_GT(j.at("seconds").at("total").get<double>(),
            j.at("seconds").at("clustering").get<double>());
  EXPECT_EQ(j.at("input").at("shape").get<std::string>(), "torus");
  EXPECT_TRUE(fs::exists(out / "charts.png"));
  EXPECT_TRUE(fs::exists(out / "atlas.json"));
}

}  // namespace
}  // namespace rectatlas
