// `rectatlas info`: what --strict's help says, the report's repairs and the reader's warnings
// (text and --json), and its figures at scales near the ends of the doubles.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::run_cli;

// The CLI's stdout alone (its stderr discarded), for --json.
CliRun stdout_of(const std::string& args) {
  return test::run_shell(std::string("'") + RECTATLAS_CLI + "' " + args + " 2>/dev/null");
}

// The lines of a text report whose name (the first 22 characters) is `name`, without it.
std::vector<std::string> report_lines(const std::string& report, const std::string& name) {
  std::vector<std::string> found;
  std::size_t at = 0;
  while (at < report.size()) {
    std::size_t end = report.find('\n', at);
    if (end == std::string::npos) end = report.size();
    const std::string line = report.substr(at, end - at);
    if (line.size() > 22 && line.compare(0, name.size(), name) == 0 &&
        line.find_first_not_of(' ', name.size()) == 22)
      found.push_back(line.substr(22));
    at = end + 1;
  }
  return found;
}

// --strict used to be described as rejecting only non-manifold input; it rejects every change
// to the surface (RepairOptions::strict) and still triangulates, welds and drops unreferenced
// vertices.
TEST(CliInfo, StrictHelpNamesWhatItRejectsAndAllows) {
  for (const char* command : {"info", "cluster", "atlas"}) {
    SCOPED_TRACE(command);
    const CliRun run = run_cli(std::string(command) + " --help");
    EXPECT_EQ(run.exit_code, 0);
    const std::size_t strict = run.output.find("--strict");
    ASSERT_NE(strict, std::string::npos) << run.output;
    const std::string help =
        run.output.substr(strict, run.output.find("\n  --weld", strict) - strict);
    for (const char* word :
         {"removed faces", "repeated vertex", "zero area", "duplicate", "fan", "non-manifold",
          "re-orientation", "triangulating polygons", "unreferenced vertices"})
      EXPECT_NE(help.find(word), std::string::npos) << word << " in: " << help;
  }
}

// Two quads, the first a bow-tie only a fan covers, after a line with an unknown keyword.
class CliInfoReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir("cli_info");
    file_ = (dir_ / "bowtie.obj").string();
    std::ofstream(file_) << "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\n"
                            "v 2 0 0\nv 3 0 0\nv 3 1 0\nv 2 1 0\n"
                            "vx 1 2 3\nf 1 2 3 4\nf 5 6 7 8\n";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
  std::string file_;
};

constexpr const char* kKeywordWarning = "1 line with an unknown keyword skipped: line 9 ('vx')";
constexpr const char* kRepairs =
    "4 triangles made from polygons; 1 self-intersecting or degenerate polygons triangulated as "
    "fans";

// The reader's warning was listed on the "repairs" line, as if something had been repaired.
TEST_F(CliInfoReport, TextGivesTheReadersWarningsTheirOwnLine) {
  const CliRun run = run_cli("-q info '" + file_ + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(report_lines(run.output, "warnings"), std::vector<std::string>{kKeywordWarning})
      << run.output;
  EXPECT_EQ(report_lines(run.output, "repairs"), std::vector<std::string>{kRepairs}) << run.output;
}

TEST_F(CliInfoReport, JsonCountsFansAndTellsTheReadersWarnings) {
  const CliRun run = stdout_of("-q info --json '" + file_ + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  EXPECT_EQ(j.at("repairs").at("polygons_triangulated_as_fans").get<int>(), 1);
  EXPECT_EQ(j.at("repairs").at("triangles_from_polygons").get<int>(), 4);
  // "warnings" is every line, as RepairReport::warnings; "read_warnings" the reader's alone.
  EXPECT_EQ(j.at("read_warnings"), nlohmann::json::array({kKeywordWarning}));
  EXPECT_EQ(j.at("warnings"),
            nlohmann::json::array({kKeywordWarning, "4 triangles made from polygons",
                                   "1 self-intersecting or degenerate polygons triangulated as "
                                   "fans"}));
}

// Without a reader's warning there is no "warnings" line, and a clean file's repairs are none.
TEST_F(CliInfoReport, CleanFileHasNoWarningsLine) {
  std::ofstream(file_) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const CliRun run = run_cli("-q info '" + file_ + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(report_lines(run.output, "warnings").empty()) << run.output;
  EXPECT_EQ(report_lines(run.output, "repairs"), std::vector<std::string>{"none"});
}

// A triangle near 1e300 had its diagonal and edge lengths reported as inf, near 1e-300 as 0:
// their squares overflowed or underflowed. Its area, sqrt(3)/2 · 1e±600, is beyond the doubles
// and is rightly inf (null in JSON) or 0; at 1e±150 it is a double and is reported.
TEST_F(CliInfoReport, FiguresAtTheEndsOfTheDoubles) {
  for (const std::string v : {"1e300", "1e-300", "1e150", "1e-150"}) {
    SCOPED_TRACE(v);
    const double s = std::stod(v);
    std::ofstream(file_) << "v " + v + " 0 0\nv 0 " + v + " 0\nv 0 0 " + v + "\nf 1 2 3\n";
    const CliRun run = stdout_of("-q info --json '" + file_ + "'");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json j = nlohmann::json::parse(run.output);
    EXPECT_NEAR(j.at("bounding_box").at("diagonal").get<double>() / (std::sqrt(3.0) * s), 1.0,
                1e-12);
    for (const char* k : {"min", "mean", "median", "max"})
      EXPECT_NEAR(j.at("edge_length").at(k).get<double>() / (std::sqrt(2.0) * s), 1.0, 1e-12) << k;
    const double area = std::sqrt(3.0) / 2.0 * s * s;
    if (std::isinf(area))
      EXPECT_TRUE(j.at("area").is_null()) << j.at("area");
    else if (area == 0.0)
      EXPECT_EQ(j.at("area").get<double>(), 0.0);
    else
      EXPECT_NEAR(j.at("area").get<double>() / area, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace rectatlas
