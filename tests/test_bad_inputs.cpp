// The bad-input corpus (tests/data/bad): for each row of expected.tsv
// (`file<TAB>exit code<TAB>stderr line`, `{path}` standing for the file's path), the CLI's
// `info` command must exit with that code and print exactly that line on stderr; for exit code 3
// the library itself (read_soup + repair) must throw an InputError with the same message.

#include <gtest/gtest.h>
#include <rectatlas/error.h>
#include <rectatlas/io.h>
#include <rectatlas/repair.h>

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

}  // namespace
}  // namespace rectatlas
