// End to end: `rectatlas atlas` on built-in and shared meshes, checked by the independent
// reader of tests/atlas_checker.h against invariants 1–5 of docs/architecture.md.

#include <rectatlas/chart/chart.h>
#include <rectatlas/io/read.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "atlas_checker.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;
using test::Capture;
using test::run_cli;

fs::path scratch(const std::string& name) { return test::scratch_dir("atlas_" + name); }

std::string describe(const test::AtlasCheck& c) {
  std::string s;
  for (const auto& v : c.violations) s += "\n  " + v;
  return s;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}

// Runs the CLI on `file` at three γ (from three resolutions) and checks every output; under
// ASan, where every run is ten times slower, at one (the Release build covers all three).
void check_three_gammas(const std::string& file, const std::string& name,
                        const std::string& extra = "") {
  const std::vector<int> resolutions =
      RECTATLAS_TEST_ASAN ? std::vector<int>{512} : std::vector<int>{128, 512, 1024};
  for (const int resolution : resolutions) {
    SCOPED_TRACE(name + " at --resolution " + std::to_string(resolution));
    const fs::path out = scratch(name + "_" + std::to_string(resolution));
    const test::CliRun run = run_cli("-q atlas '" + file + "' -o '" + out.string() +
                                     "' --resolution " + std::to_string(resolution) + " " + extra);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const test::AtlasCheck c = test::check_atlas_output(out.string());
    EXPECT_TRUE(c.violations.empty()) << describe(c);
    EXPECT_GT(c.charts, 0U);
    EXPECT_GT(c.stretch_efficiency, 0.0);
    for (const char* picture : {"atlas.png", "stretch.png", "preview.png"})
      EXPECT_GT(fs::file_size(out / picture), 100U) << picture;
    fs::remove_all(out);
  }
}

void write_shape(const Mesh& mesh, const fs::path& path) { io::write_obj(path.string(), mesh); }

TEST(AtlasCli, BuiltInShapesAtThreeGammas) {
  const fs::path dir = scratch("shapes");
  for (shapes::Shape s : shapes::all_shapes()) {
    const std::string name(shapes::shape_name(s));
    write_shape(shapes::make_shape(s, 4000), dir / (name + ".obj"));
    check_three_gammas((dir / (name + ".obj")).string(), name);
  }
}

TEST(AtlasCli, TinyAndSimpleMeshesAtThreeGammas) {
  const fs::path dir = scratch("tiny");
  const std::pair<const char*, Mesh> meshes[] = {
      {"tetrahedron", shapes::tetrahedron()}, {"triangle", shapes::single_triangle()},
      {"grid", shapes::grid(6, 4, 3.0, 2.0)}, {"cylinder", shapes::cylinder(24, 12, 1.0, 3.0)},
      {"torus", shapes::torus(24, 12)},
  };
  for (const auto& [name, mesh] : meshes) {
    write_shape(mesh, dir / (std::string(name) + ".obj"));
    check_three_gammas((dir / (std::string(name) + ".obj")).string(), name);
  }
}

TEST(AtlasCli, CoarseMeshGetsAWarningDenseOneDoesNot) {
  // A 64-sided cylinder of one row of tall quads with fanned caps, as CAD exports it: SE near 0
  // (docs/chart.md), and with its mesh kept (--refine 0) stderr says why and what helps. Spot,
  // denser, gets no such line.
  const fs::path dir = scratch("coarse");
  std::vector<Eigen::Vector3d> p;
  std::vector<std::array<Index, 3>> t;
  const Index n = 64;
  for (const double z : {0.0, 3.0})
    for (Index i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      p.emplace_back(std::cos(a), std::sin(a), z);
    }
  p.emplace_back(0.0, 0.0, 0.0);
  p.emplace_back(0.0, 0.0, 3.0);
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    t.push_back({i, j, n + j});
    t.push_back({i, n + j, n + i});
    t.push_back({2 * n, j, i});
    t.push_back({2 * n + 1, n + i, n + j});
  }
  write_shape(Mesh::from_triangles(p, t), dir / "cylinder.obj");
  const test::CliRun coarse = run_cli("-q atlas '" + (dir / "cylinder.obj").string() + "' -o '" +
                                      (dir / "a").string() + "' --refine 0");
  ASSERT_EQ(coarse.exit_code, 0) << coarse.output;
  EXPECT_NE(coarse.output.find("the triangles are large against the charts"), std::string::npos)
      << coarse.output;
  // With the long edges bisected first, SE comes up and the warning goes.
  const test::CliRun refined = run_cli("-q atlas '" + (dir / "cylinder.obj").string() + "' -o '" +
                                       (dir / "r").string() + "' --refine 0.5");
  ASSERT_EQ(refined.exit_code, 0) << refined.output;
  EXPECT_EQ(refined.output.find("warning"), std::string::npos) << refined.output;
  const nlohmann::json before = read_json(dir / "a" / "atlas.json");
  const nlohmann::json after = read_json(dir / "r" / "atlas.json");
  EXPECT_GT(after.at("input").at("refined").at("edges_split").get<std::size_t>(), 0U);
  EXPECT_GT(after.at("metrics").at("stretch_efficiency").get<double>(),
            before.at("metrics").at("stretch_efficiency").get<double>() + 0.2);
  for (const char* bad : {"-1", "abc", "0.5x"}) {
    const test::CliRun r = run_cli("-q atlas '" + (dir / "cylinder.obj").string() + "' -o '" +
                                   (dir / "bad").string() + "' --refine " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.output.find("expected auto or a number in [0, 100], got " + std::string(bad)),
              std::string::npos)
        << r.output;
  }
  const std::string spot = std::string(RECTATLAS_SHARED_MESHES) + "/spot.obj";
  const test::CliRun dense = run_cli("-q atlas '" + spot + "' -o '" + (dir / "b").string() + "'");
  ASSERT_EQ(dense.exit_code, 0) << dense.output;
  EXPECT_EQ(dense.output.find("warning"), std::string::npos) << dense.output;
  fs::remove_all(dir);
}

TEST(AtlasCli, AutoRefineKeepsTheBetterAtlas) {
  // --refine auto (the default) makes a coarse mesh into an atlas with its long edges bisected
  // and without, and keeps the higher TE: a 32 x 16 UV sphere gains from the bisection (SE 0.79
  // without); a 12-triangle box has six exact squares as it is, with nothing to gain.
  const fs::path dir = scratch("auto_refine");
  write_shape(shapes::sphere(32, 16), dir / "sphere.obj");
  write_shape(shapes::cube(1), dir / "box.obj");
  const auto atlas = [&](const std::string& name, const std::string& refine) {
    const fs::path out = dir / (name + "_" + refine);
    const test::CliRun r = run_cli("atlas '" + (dir / (name + ".obj")).string() + "' -o '" +
                                   out.string() + "' --refine " + refine);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(refine == "auto" ? "note" : "wrote"), std::string::npos) << r.output;
    return read_json(out / "atlas.json");
  };
  const auto te = [](const nlohmann::json& j) {
    return j.at("metrics").at("texture_efficiency").get<double>();
  };
  const nlohmann::json sphere_kept = atlas("sphere", "0"), sphere = atlas("sphere", "auto");
  const nlohmann::json& choice = sphere.at("input").at("auto_refine");
  EXPECT_EQ(choice.at("kept"), "refined");
  EXPECT_GT(sphere.at("input").at("refined").at("edges_split").get<std::size_t>(), 0U);
  EXPECT_DOUBLE_EQ(choice.at("texture_efficiency_unrefined").get<double>(), te(sphere_kept));
  EXPECT_DOUBLE_EQ(choice.at("texture_efficiency_refined").get<double>(), te(sphere));
  EXPECT_GT(sphere.at("metrics").at("stretch_efficiency").get<double>(),
            sphere_kept.at("metrics").at("stretch_efficiency").get<double>() + 0.1);

  const nlohmann::json box = atlas("box", "auto");
  EXPECT_EQ(box.at("input").at("auto_refine").at("kept"), "unrefined");
  EXPECT_FALSE(box.at("input").at("auto_refine").at("compared").get<bool>());
  EXPECT_TRUE(box.at("input").at("auto_refine").at("texture_efficiency_refined").is_null());
  EXPECT_FALSE(box.at("input").contains("refined"));
  EXPECT_EQ(box.at("charts").size(), 6U);
  EXPECT_DOUBLE_EQ(box.at("metrics").at("stretch_efficiency").get<double>(), 1.0);
  fs::remove_all(dir);
}

TEST(AtlasCli, SeveralComponents) {
  const fs::path dir = scratch("components");
  Mesh a = shapes::cube(3), b = shapes::torus(16, 8);
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<Index, 3>> tris;
  double shift = 0.0;
  for (const Mesh* m : {&a, &b}) {
    const auto base = static_cast<Index>(points.size());
    for (Vertex v : m->vertices()) points.push_back(m->position(v) + Eigen::Vector3d(shift, 0, 0));
    shift += 4.0;
    for (Face f : m->faces()) {
      const auto vs = m->vertices(f);
      tris.push_back({base + vs[0].idx(), base + vs[1].idx(), base + vs[2].idx()});
    }
  }
  write_shape(Mesh::from_triangles(points, tris), dir / "two.obj");
  check_three_gammas((dir / "two.obj").string(), "two_components");
}

TEST(AtlasCli, SharedMeshesAtThreeGammas) {
  const fs::path shared(RECTATLAS_SHARED_MESHES);
  if (!fs::exists(shared)) GTEST_SKIP() << "no shared meshes beside the checkout";
  for (const char* name : {"spot", "fandisk", "demosthenes-low-res", "feline", "stanford-bunny",
                           "horse", "gargoyle", "dragon"}) {
    const fs::path file = shared / (std::string(name) + ".obj");
    if (RECTATLAS_TEST_ASAN && fs::file_size(file) > 500'000) continue;  // minutes under ASan
    check_three_gammas(file.string(), name);
  }
}

TEST(AtlasCli, ReportMatchesTheContract) {
  const fs::path dir = scratch("report");
  write_shape(shapes::make_shape(shapes::Shape::kCreature, 3000), dir / "c.obj");
  const test::CliRun run = run_cli("-q atlas '" + (dir / "c.obj").string() + "' -o '" +
                                   (dir / "out").string() + "' --texels-per-unit 40");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = read_json(dir / "out" / "atlas.json");
  EXPECT_EQ(j["format"], "rectatlas-atlas");
  EXPECT_EQ(j["version"], 1);
  EXPECT_DOUBLE_EQ(j["gamma"].get<double>(), 40.0);
  for (const char* key : {"cluster", "parameterize", "pack", "total"})
    EXPECT_GE(j["seconds"][key].get<double>(), 0.0) << key;
  for (const char* key : {"stretch_efficiency", "packing_efficiency", "texture_efficiency"}) {
    EXPECT_GT(j["metrics"][key].get<double>(), 0.0) << key;
    EXPECT_LE(j["metrics"][key].get<double>(), 1.0) << key;
  }
  EXPECT_GE(j["metrics"]["stretch_efficiency"].get<double>(),
            j["metrics"]["stretch_efficiency_before_optimization"].get<double>());
}

// --corner-candidates 0 is §5.2's rule: the run matches the library with the search off, and
// differs from the default run, which searches.
TEST(AtlasCli, CornerSearchCanBeTurnedOff) {
  const fs::path dir = scratch("corners");
  const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 3000);
  write_shape(mesh, dir / "c.obj");
  const Mesh read = io::read_mesh((dir / "c.obj").string()).mesh;
  chart::ChartOptions rule;
  rule.texels_per_unit = 40.0;
  rule.corners.lower_left_candidates = 0;
  const chart::ChartSet expected = chart::parameterize(read, cluster::cluster(read), rule);
  std::vector<double> se;
  for (const std::string flags : {"--corner-candidates 0", ""}) {
    SCOPED_TRACE("flags '" + flags + "'");
    const fs::path out = dir / (flags.empty() ? "searched" : "rule");
    const test::CliRun run = run_cli("-q atlas '" + (dir / "c.obj").string() + "' -o '" +
                                     out.string() + "' --refine 0 --texels-per-unit 40 " + flags);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const test::AtlasCheck c = test::check_atlas_output(out.string());
    EXPECT_TRUE(c.violations.empty()) << describe(c);
    const nlohmann::json j = read_json(out / "atlas.json");
    EXPECT_EQ(j["options"]["corner_candidates"].get<int>(), flags.empty() ? 2 : 0);
    EXPECT_EQ(j["options"]["width_search"].get<int>(), 6);
    se.push_back(j["metrics"]["stretch_efficiency"].get<double>());
  }
  // The library's Phase II on the input against the CLI's in the canonical frame (positions
  // within 2^-33 of the input's).
  EXPECT_NEAR(se[0], expected.stats.stretch_optimized.efficiency, 1e-8);
  EXPECT_NE(se[0], se[1]) << "the search changed no chart of the creature";
  EXPECT_EQ(run_cli("-q atlas '" + (dir / "c.obj").string() + "' -o '" + (dir / "bad").string() +
                    "' --width-search -1")
                .exit_code,
            2);
}

// The border table of atlas.json is checked against mesh.obj: a run flipped or pointed at the
// wrong neighbour is found.
TEST(AtlasCli, CheckerReadsTheBorderTable) {
  const fs::path dir = scratch("borders");
  write_shape(shapes::make_shape(shapes::Shape::kCreature, 3000), dir / "c.obj");
  const fs::path out = dir / "out";
  const test::CliRun run = run_cli("-q atlas '" + (dir / "c.obj").string() + "' -o '" +
                                   out.string() + "' --resolution 256");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(test::check_atlas_output(out.string()).violations.empty());
  const nlohmann::json good = read_json(out / "atlas.json");
  const auto corrupted = [&](const char* key) {
    nlohmann::json j = good;
    for (auto& runs : j["borders"])
      for (auto& r : runs)
        if (!r["neighbour"].is_null() && r["texels"].get<int>() >= 2) {
          if (std::string(key) == "reversed")
            r["reversed"] = !r["reversed"].get<bool>();
          else
            r["neighbour"] = (r["neighbour"].get<int>() + 1) % j["charts"].size();
          std::ofstream(out / "atlas.json") << j.dump();
          return describe(test::check_atlas_output(out.string()));
        }
    return std::string("no shared run");
  };
  for (const char* key : {"reversed", "neighbour"})
    EXPECT_NE(corrupted(key).find("border table"), std::string::npos) << key;
}

// --glb needs a texture of at most 16384 pixels a side: a larger atlas is refused before any
// file is written; without --glb the same atlas is written, its preview in texel space.
TEST(AtlasCli, HugeAtlasesAndTheSampledOutputs) {
  const fs::path dir = scratch("huge");
  write_shape(shapes::tetrahedron(), dir / "t.obj");
  const std::string base = "-q atlas '" + (dir / "t.obj").string() + "' --texels-per-unit 30000";
  test::CliRun run = run_cli(base + " -o '" + (dir / "glb").string() + "' --glb", Capture::kStderr);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("at most 16384 pixels a side"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "glb" / "mesh.obj"));
  run = run_cli(base + " -o '" + (dir / "plain").string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_GT(fs::file_size(dir / "plain" / "preview.png"), 100U);
}

TEST(AtlasCli, DeterministicFiles) {
  const fs::path dir = scratch("determinism");
  write_shape(shapes::make_shape(shapes::Shape::kTorus, 4000), dir / "t.obj");
  std::string first;
  for (const char* threads : {"1", "2", "0"}) {
    const fs::path out = dir / (std::string("out") + threads);
    const test::CliRun run = run_cli("-q atlas '" + (dir / "t.obj").string() + "' -o '" +
                                     out.string() + "' --threads " + threads);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    std::ifstream in(out / "mesh.obj");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    if (first.empty()) first = text;
    EXPECT_EQ(text, first) << "threads " << threads;
  }
}

TEST(AtlasCli, BadInputsGiveTheirExitCodes) {
  const fs::path dir = scratch("bad");
  { std::ofstream(dir / "broken.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 7\n"; }
  test::CliRun run =
      run_cli("atlas '" + (dir / "broken.obj").string() + "' -o '" + (dir / "out").string() + "'",
              Capture::kStderr);
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("broken.obj"), std::string::npos) << run.output;
  run = run_cli("atlas '" + (dir / "broken.obj").string() + "' -o x --resolution 1",
                Capture::kStderr);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  run = run_cli(
      "atlas '" + (dir / "broken.obj").string() + "' -o x --resolution 64 --texels-per-unit 3",
      Capture::kStderr);
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

}  // namespace
}  // namespace rectatlas
