// The bad-input corpus (tests/data/bad): for each row of expected.tsv
// (`file<TAB>exit code<TAB>stderr line`, `{path}` standing for the file's path), the CLI's
// `info`, `cluster` and `atlas` commands must exit with that code and print exactly that line on
// stderr; for exit code 3 the library itself (read_soup + repair) must throw an InputError with
// the same message. Also what the commands say on stderr about inputs they read and repaired.

#include <gtest/gtest.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/repair.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

const std::string kBadDir = RECTATLAS_TEST_DATA "/bad";
constexpr std::string_view kPrefix = "rectatlas: error: ";

struct Row {
  std::string file;
  int exit_code = 0;
  std::string stderr_line;  // with {path} replaced
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::vector<Row> read_rows() {
  std::ifstream in(kBadDir + "/expected.tsv");
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t a = line.find('\t'), b = line.find('\t', a + 1);
    if (a == std::string::npos || b == std::string::npos) {
      ADD_FAILURE() << "malformed expected.tsv line: " << line;
      continue;
    }
    Row row;
    row.file = line.substr(0, a);
    row.exit_code = std::stoi(line.substr(a + 1, b - a - 1));
    row.stderr_line = replace_all(line.substr(b + 1), "{path}", kBadDir + "/" + row.file);
    rows.push_back(row);
  }
  return rows;
}

// The CLI with stdout discarded and stderr captured.
test::CliRun run_cli(const std::string& args) {
  return test::run_cli(args, test::Capture::kStderr);
}

TEST(BadInputs, EveryFileHasARowAndEveryRowAFile) {
  const std::vector<Row> rows = read_rows();
  ASSERT_FALSE(rows.empty());
  std::set<std::string> listed;
  for (const Row& row : rows) {
    EXPECT_TRUE(listed.insert(row.file).second) << "listed twice: " << row.file;
    EXPECT_TRUE(std::filesystem::is_regular_file(kBadDir + "/" + row.file)) << row.file;
  }
  for (const auto& entry : std::filesystem::directory_iterator(kBadDir)) {
    const std::string name = entry.path().filename().string();
    if (name != "expected.tsv") {
      EXPECT_TRUE(listed.count(name)) << "no row for " << name;
    }
  }
}

TEST(BadInputs, CliExitCodeAndMessage) {
  for (const Row& row : read_rows()) {
    SCOPED_TRACE(row.file);
    const test::CliRun r = run_cli("-q info '" + kBadDir + "/" + row.file + "'");
    EXPECT_EQ(r.exit_code, row.exit_code);
    EXPECT_EQ(r.output, row.stderr_line + "\n");
  }
}

// The same corpus through `atlas`: the same code and line, and nothing written.
TEST(BadInputs, AtlasExitCodeAndMessage) {
  const std::filesystem::path scratch = test::scratch_dir("bad_atlas");
  const std::filesystem::path out = scratch / "out";
  for (const Row& row : read_rows()) {
    SCOPED_TRACE(row.file);
    std::filesystem::remove_all(out);
    const test::CliRun r =
        run_cli("-q atlas '" + kBadDir + "/" + row.file + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, row.exit_code);
    EXPECT_EQ(r.output, row.stderr_line + "\n");
    EXPECT_FALSE(std::filesystem::exists(out / "atlas.json"));
    EXPECT_FALSE(std::filesystem::exists(out / "mesh.obj"));
  }
  std::filesystem::remove_all(scratch);
}

// The same corpus through `cluster`: the same code and line, and nothing written.
TEST(BadInputs, ClusterExitCodeAndMessage) {
  const std::filesystem::path scratch = test::scratch_dir("bad_cluster");
  const std::filesystem::path out = scratch / "out";
  for (const Row& row : read_rows()) {
    SCOPED_TRACE(row.file);
    std::filesystem::remove_all(out);
    const test::CliRun r =
        run_cli("-q cluster '" + kBadDir + "/" + row.file + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, row.exit_code);
    EXPECT_EQ(r.output, row.stderr_line + "\n");
    EXPECT_FALSE(std::filesystem::exists(out / "clusters.json"));
  }
  std::filesystem::remove_all(scratch);
}

TEST(BadInputs, LibraryThrowsTheSameInputError) {
  for (const Row& row : read_rows()) {
    if (row.exit_code != 3) continue;
    SCOPED_TRACE(row.file);
    const std::string path = kBadDir + "/" + row.file;
    ASSERT_EQ(row.stderr_line.substr(0, kPrefix.size()), kPrefix);
    try {
      const PolygonSoup soup = io::read_soup(path);
      mesh::RepairOptions options;
      options.source = path;
      mesh::repair(soup, options);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.what(), row.stderr_line.substr(kPrefix.size()));
    }
  }
}

TEST(BadInputs, DirectoriesAndMissingFiles) {
  const test::CliRun dir = run_cli("-q info '" + kBadDir + "'");
  EXPECT_EQ(dir.exit_code, 3);
  EXPECT_EQ(dir.output, std::string(kPrefix) + kBadDir + ": is a directory, not a mesh file\n");
  const std::string missing = kBadDir + "/does_not_exist.obj";
  const test::CliRun none = run_cli("-q info '" + missing + "'");
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_EQ(none.output,
            std::string(kPrefix) + missing + ": cannot open: No such file or directory\n");
  EXPECT_THROW(io::read_soup(kBadDir), InputError);
}

// A 4 x 4 grid of unit squares as OBJ text, then `extra` lines.
std::string grid_obj(const std::string& extra) {
  std::string text;
  for (int y = 0; y <= 4; ++y)
    for (int x = 0; x <= 4; ++x)
      text += "v " + std::to_string(x) + " " + std::to_string(y) + " 0\n";
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const int a = 5 * y + x + 1;
      text += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 6) +
              " " + std::to_string(a + 5) + "\n";
    }
  return text + extra;
}

// What repair changed is a note on stderr, one line, kept under -q (it is not progress); what the
// reader skipped is a warning of its own. `info` shows both in its report instead.
TEST(BadInputs, ClusterAndAtlasSayWhatWasRepaired) {
  const std::filesystem::path dir = test::scratch_dir("repair_note");
  const std::string file = (dir / "g.obj").string();
  // A zero-area face (three collinear vertices), a duplicate of the first quad's first triangle,
  // and a line with an unknown keyword.
  std::ofstream(file) << grid_obj("f 1 2 3\nf 1 2 6\nvx 0 0 0\n");
  const std::string expected =
      "rectatlas: warning: " + file +
      ": 1 line with an unknown keyword skipped: line 44 ('vx')\n"
      "rectatlas: note: " +
      file +
      ": repaired: 32 triangles made from polygons; 1 zero-area faces removed; 1 duplicate "
      "faces removed\n";
  for (const char* command : {"cluster", "atlas"}) {
    SCOPED_TRACE(command);
    const test::CliRun r = run_cli(std::string("-q ") + command + " '" + file + "' -o '" +
                                   (dir / command).string() + "'");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.output, expected);
  }
  // A clean file: nothing at all.
  std::ofstream(file) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  const test::CliRun clean =
      run_cli("-q cluster '" + file + "' -o '" + (dir / "clean").string() + "'");
  EXPECT_EQ(clean.exit_code, 0);
  EXPECT_EQ(clean.output, "");
  std::filesystem::remove_all(dir);
}

// A valid triangle is valid at any scale a double holds: it was reported as "no valid faces
// remain (1 removed as degenerate or duplicate)", exit 3.
TEST(BadInputs, HugeAndTinyCoordinatesAreRead) {
  const std::filesystem::path dir = test::scratch_dir("extreme_scale");
  for (const char* scale : {"1e300", "1e-300"}) {
    SCOPED_TRACE(scale);
    const std::string file = (dir / (std::string("t") + scale + ".obj")).string();
    const std::string s(scale);
    std::ofstream(file) << "v " + s + " 0 0\nv 0 " + s + " 0\nv 0 0 " + s + "\nf 1 2 3\n";
    const mesh::RepairResult r = io::read_mesh(file);
    EXPECT_EQ(r.mesh.num_faces(), 1U);
    EXPECT_TRUE(r.report.warnings.empty());
    const test::CliRun info = run_cli("-q info --json '" + file + "'");
    EXPECT_EQ(info.exit_code, 0);
    EXPECT_EQ(info.output, "");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rectatlas
