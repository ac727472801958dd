// `rectatlas batch`: good and bad inputs in one run, the manifest's records, resuming after a
// kill, a changed input done again, --plan, --name, lists of paths, the atlas options passed on
// to the children, --timeout, usage errors and the same records whatever --jobs.

#include <rectatlas/io/write.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_process.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A box of 12 triangles, `depth` deep: the ASan build runs these tests too, and a box's atlas
// takes it about a second (a generated shape of a thousand triangles, five).
void write_box(const fs::path& path, int depth = 1) {
  const std::string z = std::to_string(depth);
  write_text(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 " + z + "\nv 1 0 " + z + "\nv 1 1 " +
                       z + "\nv 0 1 " + z +
                       "\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
                       "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
}

// A generated shape of a thousand triangles (slower than a box).
void write_shape(const fs::path& path, shapes::Shape shape) {
  io::write_obj(path.string(), shapes::make_shape(shape, 1000));
}

// A face naming a vertex that does not exist.
void write_bad_obj(const fs::path& path) {
  write_text(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
}

// A binary PLY whose header promises more than the file holds.
void write_cut_ply(const fs::path& path) {
  write_text(path, std::string("ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "element face 1\nproperty list uchar int vertex_indices\n"
                               "end_header\n") +
                       std::string(10, '\0'));
}

std::vector<json> read_manifest(const fs::path& path) {
  std::vector<json> records;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) records.push_back(json::parse(line));
  return records;
}

test::CliRun batch(const std::string& args) { return test::run_cli("batch " + args + " -q"); }

std::string q(const fs::path& p) { return test::shell_quote(p); }

TEST(CliBatch, GoodAndBadInputsInOneRun) {
  const fs::path dir = test::scratch_dir("cli_batch_mixed");
  const fs::path in = dir / "in";
  fs::create_directories(in / "sub");
  write_box(in / "a.obj");
  write_box(in / "sub" / "b.OBJ", 2);
  write_bad_obj(in / "bad.obj");
  write_cut_ply(in / "cut.ply");
  write_text(in / "notes.md", "not a mesh\n");
  const test::CliRun run = batch(q(in) + " -o " + q(dir / "out") + " --resolution 128");
  EXPECT_EQ(run.exit_code, 4) << run.output;
  EXPECT_NE(run.output.find("4 inputs in"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("2 ok, 0 skipped (done before), 2 bad_input"), std::string::npos)
      << run.output;

  const std::vector<json> records = read_manifest(dir / "out" / "manifest.jsonl");
  ASSERT_EQ(records.size(), 4u);
  // Sorted by path: a.obj, bad.obj, cut.ply, sub/b.OBJ.
  const std::vector<std::string> outputs = {"a", "bad", "cut", "b"};
  const std::vector<std::string> keys = {"input", "output",  "size",    "hash",   "status",
                                         "exit",  "message", "seconds", "metrics"};
  for (std::size_t k = 0; k < 4; ++k) {
    const json& r = records[k];
    EXPECT_EQ(r["output"], outputs[k]);
    std::vector<std::string> got;
    for (const auto& [key, value] : r.items()) got.push_back(key);
    EXPECT_EQ(got.size(), keys.size());
    EXPECT_TRUE(fs::path(r["input"].get<std::string>()).is_absolute());
    EXPECT_EQ(r["size"].get<std::uintmax_t>(), fs::file_size(r["input"].get<std::string>()));
    EXPECT_EQ(r["hash"].get<std::string>().size(), 8u + 16u);
    EXPECT_EQ(r["hash"].get<std::string>().rfind("fnv1a64:", 0), 0u);
  }
  // Written in order: the raw line keeps the fields as the manifest format has them.
  std::ifstream raw(dir / "out" / "manifest.jsonl");
  std::string first;
  std::getline(raw, first);
  EXPECT_EQ(first.rfind("{\"input\":", 0), 0u) << first;
  EXPECT_NE(first.find("\"seconds\":"), std::string::npos);
  EXPECT_LT(first.find("\"status\":"), first.find("\"metrics\":"));

  for (std::size_t k : {0u, 3u}) {
    const json& r = records[k];
    EXPECT_EQ(r["status"], "ok") << r.dump();
    EXPECT_EQ(r["exit"], 0);
    for (const char* m :
         {"stretch_efficiency", "packing_efficiency", "texture_efficiency", "l2_stretch",
          "max_stretch", "charts", "width", "height", "faces", "vertices"})
      EXPECT_TRUE(r["metrics"].contains(m)) << m;
    EXPECT_GT(r["metrics"]["texture_efficiency"].get<double>(), 0.3);
    EXPECT_EQ(r["metrics"]["faces"], 12);
    EXPECT_EQ(r["metrics"]["charts"], 6);
    EXPECT_TRUE(fs::exists(dir / "out" / r["output"].get<std::string>() / "atlas.json"));
  }
  EXPECT_EQ(records[1]["status"], "bad_input");
  EXPECT_EQ(records[1]["exit"], 3);
  EXPECT_TRUE(records[1]["metrics"].is_null());
  EXPECT_NE(records[1]["message"].get<std::string>().find("bad.obj"), std::string::npos)
      << records[1]["message"];
  EXPECT_EQ(records[1]["message"].get<std::string>().find("rectatlas: error:"), std::string::npos);
  EXPECT_EQ(records[2]["status"], "bad_input");
  EXPECT_NE(records[2]["message"].get<std::string>().find("cut.ply"), std::string::npos)
      << records[2]["message"];

  const json summary = json::parse(test::read_all(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["inputs"], 4);
  EXPECT_EQ(summary["counts"]["ok"], 2);
  EXPECT_EQ(summary["counts"]["bad_input"], 2);
  EXPECT_EQ(summary["counts"]["failed"], 0);
  EXPECT_EQ(summary["slowest"].size(), 4u);
  EXPECT_EQ(summary["lowest_texture_efficiency"].size(), 2u);
}

TEST(CliBatch, ResumesAfterAKillWithoutRedoingFinishedMeshes) {
  const fs::path dir = test::scratch_dir("cli_batch_resume");
  const fs::path in = dir / "in";
  fs::create_directories(in);
  // The second is slower, so that the kill after the first record finds it running.
  write_box(in / "a.obj");
  write_shape(in / "b.obj", shapes::Shape::kTorus);
  write_box(in / "c.obj", 2);
  write_box(in / "d.obj", 3);
  const fs::path out = dir / "out";
  const fs::path manifest = out / "manifest.jsonl";
  std::size_t finished = 0;
  {
    test::CliProcess run({"batch", in.string(), "-o", out.string(), "--resolution", "64", "-q"});
    // Killed as soon as the first record is there, while the next child runs.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (run.running() && std::chrono::steady_clock::now() < until &&
           test::read_all(manifest).find('\n') == std::string::npos)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(run.pid(), SIGKILL);
    run.wait();
    finished = read_manifest(manifest).size();
  }
  ASSERT_GE(finished, 1u);
  ASSERT_LT(finished, 4u) << "the run ended before it was killed";
  const std::vector<json> before = read_manifest(manifest);
  std::map<std::string, fs::file_time_type> mtimes;
  for (const json& r : before)
    mtimes[r["output"]] = fs::last_write_time(out / r["output"].get<std::string>() / "atlas.json");
  // A torn last line, as a kill inside a write would leave it.
  std::ofstream(manifest, std::ios::app) << R"({"input": "/x.obj", "output": "x", "si)";

  const test::CliRun again = batch(q(in) + " -o " + q(out) + " --resolution 64");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find(std::to_string(4 - finished) + " ok, " + std::to_string(finished) +
                              " skipped (done before)"),
            std::string::npos)
      << again.output;
  const std::vector<json> after = read_manifest(manifest);
  ASSERT_EQ(after.size(), 4u);
  for (std::size_t k = 0; k < finished; ++k) {
    EXPECT_EQ(after[k], before[k]);  // the old record, seconds and all
    EXPECT_EQ(fs::last_write_time(out / before[k]["output"].get<std::string>() / "atlas.json"),
              mtimes[before[k]["output"]]);
  }
  for (const json& r : after) EXPECT_EQ(r["status"], "ok") << r.dump();
  const json summary = json::parse(test::read_all(out / "summary.json"));
  EXPECT_EQ(summary["counts"]["skipped"], finished);
  EXPECT_EQ(summary["counts"]["ok"], 4 - finished);
}

TEST(CliBatch, PlanAndAChangedInput) {
  const fs::path dir = test::scratch_dir("cli_batch_changed");
  const fs::path in = dir / "in";
  fs::create_directories(in);
  write_box(in / "a.obj");
  write_box(in / "b.obj", 2);
  const fs::path out = dir / "out";
  const auto plan = [&] {
    const test::CliRun p =
        test::run_cli("batch " + q(in) + " -o " + q(out) + " --plan", test::Capture::kBoth);
    EXPECT_EQ(p.exit_code, 0) << p.output;
    std::vector<json> lines;
    std::istringstream s(p.output);
    for (std::string line; std::getline(s, line);) lines.push_back(json::parse(line));
    return lines;
  };
  std::vector<json> first = plan();
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0]["output"], "a");
  EXPECT_EQ(first[0]["input"], (in / "a.obj").string());
  EXPECT_EQ(first[0]["size"].get<std::uintmax_t>(), fs::file_size(in / "a.obj"));
  EXPECT_FALSE(first[0]["skip"].get<bool>());
  EXPECT_FALSE(fs::exists(out)) << "--plan runs nothing";

  ASSERT_EQ(batch(q(in) + " -o " + q(out) + " --resolution 128").exit_code, 0);
  const std::vector<json> done = read_manifest(out / "manifest.jsonl");
  EXPECT_EQ(done[0]["hash"], first[0]["hash"]);
  std::vector<json> second = plan();
  EXPECT_TRUE(second[0]["skip"].get<bool>());
  EXPECT_TRUE(second[1]["skip"].get<bool>());

  write_box(in / "b.obj", 5);
  std::vector<json> third = plan();
  EXPECT_TRUE(third[0]["skip"].get<bool>());
  EXPECT_FALSE(third[1]["skip"].get<bool>());
  EXPECT_NE(third[1]["hash"], second[1]["hash"]);
  // An output folder that is gone is made again, too.
  fs::remove_all(out / "a");
  EXPECT_FALSE(plan()[0]["skip"].get<bool>());

  const test::CliRun again = batch(q(in) + " -o " + q(out) + " --resolution 128");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("2 ok, 0 skipped"), std::string::npos) << again.output;
  const std::vector<json> redone = read_manifest(out / "manifest.jsonl");
  ASSERT_EQ(redone.size(), 2u);
  EXPECT_EQ(redone[1]["hash"], third[1]["hash"]);
  EXPECT_NE(redone[1]["metrics"], done[1]["metrics"]);
  const test::CliRun third_run = batch(q(in) + " -o " + q(out) + " --resolution 128");
  EXPECT_NE(third_run.output.find("0 ok, 2 skipped"), std::string::npos) << third_run.output;
}

TEST(CliBatch, ListsNamesAndPassedOptions) {
  const fs::path dir = test::scratch_dir("cli_batch_list");
  fs::create_directories(dir / "x");
  fs::create_directories(dir / "y");
  write_box(dir / "x" / "m.obj");
  write_box(dir / "y" / "m.obj", 2);
  write_text(dir / "list.lst",
             "# two meshes of one name, one named twice\n\nx/m.obj\n  y/m.obj\n"
             "x/../x/m.obj\n");
  const fs::path out = dir / "out";
  const test::CliRun run =
      batch(q(dir / "list.lst") + " -o " + q(out) + " --resolution 64 --square --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<json> records = read_manifest(out / "manifest.jsonl");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0]["input"], (dir / "x" / "m.obj").string());
  EXPECT_EQ(records[0]["output"], "m");
  EXPECT_EQ(records[1]["input"], (dir / "y" / "m.obj").string());
  EXPECT_EQ(records[1]["output"], "m-2");
  // The atlas options reach the children: 64 texels a side rather than the default 1024.
  for (const json& r : records) {
    EXPECT_LE(r["metrics"]["width"].get<int>(), 128) << r.dump();
    EXPECT_EQ(r["metrics"]["width"], r["metrics"]["height"]) << r.dump();
    const json atlas =
        json::parse(test::read_all(out / r["output"].get<std::string>() / "atlas.json"));
    EXPECT_EQ(atlas["options"]["resolution"], 64);
    EXPECT_TRUE(atlas["options"]["square"].get<bool>());
  }

  const test::CliRun named =
      batch(q(dir / "x" / "m.obj") + " -o " + q(out) + " --name chosen --resolution 64");
  ASSERT_EQ(named.exit_code, 0) << named.output;
  EXPECT_TRUE(fs::exists(out / "chosen" / "atlas.json"));
  const std::vector<json> one = read_manifest(out / "manifest.jsonl");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0]["output"], "chosen");
}

TEST(CliBatch, TimeoutKillsAChild) {
  const fs::path dragon = fs::path(RECTATLAS_SHARED_MESHES) / "dragon.obj";
  if (!fs::exists(dragon)) GTEST_SKIP() << "no " << dragon;
  const fs::path dir = test::scratch_dir("cli_batch_timeout");
  const auto start = std::chrono::steady_clock::now();
  const test::CliRun run =
      batch(q(dragon) + " -o " + q(dir / "out") + " --timeout 1 --resolution 4096");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(run.exit_code, 4) << run.output;
  EXPECT_LT(seconds, 10.0);
  const std::vector<json> records = read_manifest(dir / "out" / "manifest.jsonl");
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0]["status"], "timeout");
  EXPECT_EQ(records[0]["exit"], -9);
  EXPECT_GE(records[0]["seconds"].get<double>(), 1.0);
  EXPECT_NE(run.output.find("1 timeout"), std::string::npos) << run.output;
}

TEST(CliBatch, UsageErrors) {
  const fs::path dir = test::scratch_dir("cli_batch_usage");
  fs::create_directories(dir / "empty");
  write_bad_obj(dir / "a.obj");
  write_bad_obj(dir / "b.obj");
  const auto expect = [](const test::CliRun& run, const std::string& message) {
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find(message), std::string::npos) << run.output;
  };
  expect(batch(q(dir / "empty") + " -o " + q(dir / "out")), "no mesh file");
  expect(batch(q(dir / "missing.obj.d") + " -o " + q(dir / "out")), "no such file or folder");
  expect(batch(q(dir / "a.obj") + " " + q(dir / "b.obj") + " -o " + q(dir / "out") + " --name n"),
         "--name takes exactly one input, the inputs name 2 files");
  expect(batch(q(dir / "a.obj") + " -o " + q(dir / "out") + " --name ../up"), "--name '../up'");
  expect(batch(q(dir) + " -o " + q(dir / "out") + " --jobs -1"), "--jobs");
  expect(batch(q(dir) + " -o " + q(dir / "out") + " --resolution 1"), "--resolution");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CliBatch, TheSameRecordsWhateverTheJobs) {
  const fs::path dir = test::scratch_dir("cli_batch_jobs");
  const fs::path in = dir / "in";
  fs::create_directories(in);
  write_box(in / "a.obj");
  write_box(in / "b.obj", 2);
  write_box(in / "c.obj", 3);
  write_bad_obj(in / "d.obj");
  std::vector<std::vector<json>> runs;
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir / (std::string("out") + jobs);
    const test::CliRun run = batch(q(in) + " -o " + q(out) + " --resolution 128 --jobs " + jobs);
    EXPECT_EQ(run.exit_code, 4) << run.output;
    std::vector<json> records = read_manifest(out / "manifest.jsonl");
    for (json& r : records) r.erase("seconds");
    runs.push_back(records);
  }
  ASSERT_EQ(runs[0].size(), 4u);
  EXPECT_EQ(runs[0], runs[1]);
}

}  // namespace
}  // namespace rectatlas
