// Output folders of the CLI (apps/rectatlas/output_dir.h): one run at a time per folder, what a
// killed run leaves never blocks the next, an interrupted swap ends as one whole set of files,
// and a folder that cannot be written is a usage error found before any computing.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "cli_process.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

using test::CliProcess;
using test::CliRun;
using test::read_all;
using test::run_cli;
using test::shell_quote;

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    files[e.path().filename().string()] = read_all(e.path());
  return files;
}

const std::set<std::string> kClusterFiles = {"clusters.obj", "clusters.json", "charts.png"};
const std::set<std::string> kAtlasFiles = {"mesh.obj", "atlas.json", "atlas.png", "stretch.png",
                                           "preview.png"};

//! The lock a run takes on its output folder, taken here the way rectatlas takes it.
class HeldLock {
 public:
  explicit HeldLock(const fs::path& dir) {
    fd_ = open((dir / ".rectatlas-lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    EXPECT_GE(fd_, 0);
    EXPECT_EQ(flock(fd_, LOCK_EX | LOCK_NB), 0);
    const std::string line = "pid " + std::to_string(getpid()) + " on host test-host\n";
    EXPECT_EQ(write(fd_, line.data(), line.size()), static_cast<ssize_t>(line.size()));
  }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;
  ~HeldLock() { close(fd_); }  // the file stays, as a killed run leaves it

 private:
  int fd_ = -1;
};

//! A scratch folder holding a small torus (1008 faces) that rectatlas's demo wrote.
class OutputFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(test::scratch_dir("output_folder"));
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
  void SetUp() override {
    dir_ = *root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir_);
  }
  CliRun cluster(const fs::path& out, const std::string& extra = "") {
    return run_cli("-q cluster " + shell_quote(*mesh_) + " -o " + shell_quote(out) + " " + extra);
  }
  static fs::path* root_;
  static fs::path* mesh_;
  fs::path dir_;
};

fs::path* OutputFolder::root_ = nullptr;
fs::path* OutputFolder::mesh_ = nullptr;

// While another process holds the folder's lock, a run is refused at once, naming the holder,
// and the holder's working folder is left alone; once it is free, what it left is no content.
TEST_F(OutputFolder, AFolderInUseIsRefused) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out / ".rectatlas-run-inuse");
  std::ofstream(out / ".rectatlas-run-inuse" / "clusters.json") << "{}\n";
  {
    const HeldLock lock(out);
    const CliRun run = cluster(out, "--overwrite");
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(out.string() + " is being written by another rectatlas run (pid " +
                              std::to_string(getpid()) +
                              " on host test-host); wait for it or "
                              "choose another folder"),
              std::string::npos)
        << run.output;
    EXPECT_TRUE(fs::exists(out / ".rectatlas-run-inuse" / "clusters.json"))
        << "the working folder of the run writing there was removed";
    EXPECT_FALSE(fs::exists(out / "clusters.json"));
  }
  // The lock file and the working folder are what a killed run leaves: neither is content.
  const CliRun run = cluster(out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(entries(out), kClusterFiles) << "nothing hidden stays behind";
}

// Two real runs: the second, started while the first writes, is refused; the first finishes.
TEST_F(OutputFolder, SecondRunIsRefusedWhileTheFirstWrites) {
  const fs::path out = dir_ / "out";
  CliProcess first({"-q", "demo", "--shape", "torus", "--triangles", "20000", "-o", out.string()});
  // The first run names itself in the lock file once it holds the lock.
  const std::string holder = "pid " + std::to_string(first.pid()) + " on host ";
  while (first.running() && read_all(out / ".rectatlas-lock").rfind(holder, 0) != 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(first.running()) << "the first run ended without ever holding the folder's lock";
  const CliRun second = cluster(out, "--overwrite");
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("is being written by another rectatlas run (" + holder),
            std::string::npos)
      << second.output;
  EXPECT_EQ(first.wait(), 0);
  std::set<std::string> expected = kClusterFiles;
  expected.insert(kAtlasFiles.begin(), kAtlasFiles.end());
  expected.insert("torus.obj");
  EXPECT_EQ(entries(out), expected);
}

// SIGKILL while a run computes: its working folder neither blocks nor survives the next run.
TEST_F(OutputFolder, KilledRunLeavesNoContent) {
  const fs::path out = dir_ / "out";
  CliProcess killed(
      {"-q", "demo", "--shape", "creature", "--triangles", "200000", "-o", out.string()});
  const auto working = [&out] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec))
      if (e.path().filename().string().rfind(".rectatlas-run-", 0) == 0) return true;
    return false;
  };
  while (killed.running() && !working()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(killed.running()) << "the run ended before it was killed";
  kill(killed.pid(), SIGKILL);
  EXPECT_EQ(killed.wait(), 128 + SIGKILL);
  ASSERT_TRUE(working());

  const CliRun run = cluster(out);  // no --overwrite
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(entries(out), kClusterFiles);
}

// A run killed after each rename of its swap: the next run finds the earlier outputs whole
// (killed before the commit point) or the new ones whole (after it), and nothing hidden.
TEST_F(OutputFolder, InterruptedSwapEndsAsOneWholeSet) {
  const fs::path earlier = dir_ / "atlas";
  CliRun run = run_cli("-q atlas " + shell_quote(*mesh_) + " -o " + shell_quote(earlier));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const fs::path fresh = dir_ / "cluster";
  ASSERT_EQ(cluster(fresh).exit_code, 0);
  std::map<std::string, std::string> old_set = contents(earlier);
  old_set["notes.txt"] = "mine\n";
  std::map<std::string, std::string> new_set = contents(fresh);
  new_set["notes.txt"] = "mine\n";
  // The time and the peak memory differ from run to run.
  const auto without_seconds = [](const std::string& text) {
    nlohmann::json j = nlohmann::json::parse(text);
    j.erase("seconds");
    j.erase("memory");
    return j;
  };
  // 5 outputs aside, the commit, 3 outputs in.
  const int renames = static_cast<int>(kAtlasFiles.size() + 1 + kClusterFiles.size());
  for (int k = 1; k <= renames; ++k) {
    SCOPED_TRACE("killed after rename " + std::to_string(k));
    const fs::path out = dir_ / ("out" + std::to_string(k));
    fs::create_directories(out);
    for (const auto& [name, bytes] : old_set) std::ofstream(out / name, std::ios::binary) << bytes;
    CliProcess swap({"-q", "cluster", mesh_->string(), "-o", out.string(), "--overwrite"},
                    {"RECTATLAS_TEST_KILL_AFTER_RENAMES=" + std::to_string(k)});
    ASSERT_EQ(swap.wait(), 128 + SIGKILL) << "the test hook did not kill the run";
    // Any next run recovers the folder first, this one before it fails on its input.
    run = run_cli("-q cluster " + shell_quote(dir_ / "missing.obj") + " -o " + shell_quote(out) +
                  " --overwrite");
    EXPECT_EQ(run.exit_code, 3) << run.output;
    const std::map<std::string, std::string> found = contents(out);
    if (k <= static_cast<int>(kAtlasFiles.size())) {
      EXPECT_EQ(found, old_set);
      continue;
    }
    std::set<std::string> names;
    for (const auto& [name, bytes] : found) names.insert(name);
    std::set<std::string> expected = kClusterFiles;
    expected.insert("notes.txt");
    ASSERT_EQ(names, expected);
    EXPECT_EQ(found.at("clusters.obj"), new_set.at("clusters.obj"));
    EXPECT_EQ(found.at("charts.png"), new_set.at("charts.png"));
    EXPECT_EQ(without_seconds(found.at("clusters.json")),
              without_seconds(new_set.at("clusters.json")));
  }
}

// A refused run lets go of the folder and leaves no lock file in it.
TEST_F(OutputFolder, RefusedRunLeavesTheFolderAsItWas) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine\n";
  const CliRun run = cluster(out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("is not empty (it holds notes.txt)"), std::string::npos) << run.output;
  EXPECT_EQ(entries(out), std::set<std::string>{"notes.txt"});
}

// Folder problems are exit 2, found before the input is even read (a missing input is exit 3).
TEST_F(OutputFolder, UnwritableFolderIsAUsageErrorFoundFirst) {
  const fs::path missing = dir_ / "missing.obj";
  CliRun run = run_cli("-q cluster " + shell_quote(missing) + " -o ''");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("the output folder is an empty name"), std::string::npos) << run.output;

  const fs::path file = dir_ / "a-file";
  std::ofstream(file) << "not a folder\n";
  for (const char* command : {"cluster", "atlas"}) {
    run = run_cli(std::string("-q ") + command + " " + shell_quote(missing) + " -o " +
                  shell_quote(file / "sub"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("cannot create the output folder " + (file / "sub").string()),
              std::string::npos)
        << run.output;
    // With a valid input, too: exit 2, not 1 after the whole run.
    run = run_cli(std::string("-q ") + command + " " + shell_quote(*mesh_) + " -o " +
                  shell_quote(file / "sub"));
    EXPECT_EQ(run.exit_code, 2) << run.output;
  }
  run = run_cli("-q demo --triangles 1000 -o " + shell_quote(file / "sub"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(read_all(file), "not a folder\n");
}

TEST_F(OutputFolder, ReadOnlyFolderIsAUsageError) {
  if (geteuid() == 0) GTEST_SKIP() << "running as root, which may write into a read-only folder";
  const fs::path out = dir_ / "read-only";
  fs::create_directories(out);
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
  const CliRun run =
      run_cli("-q cluster " + shell_quote(dir_ / "missing.obj") + " -o " + shell_quote(out));
  fs::permissions(out, fs::perms::owner_all);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("cannot write in the output folder"), std::string::npos) << run.output;
}

// A run that fails removes the folders it made for its output.
TEST_F(OutputFolder, FailedRunRemovesTheFolderItMade) {
  const CliRun run = run_cli("-q cluster " + shell_quote(dir_ / "missing.obj") + " -o " +
                             shell_quote(dir_ / "new" / "sub"));
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_FALSE(fs::exists(dir_ / "new"));
}

}  // namespace
}  // namespace rectatlas
