// Reading an atlas folder back (apps/rectatlas/atlas_folder.h): a folder written by the real
// `rectatlas atlas` comes back as the chart set and atlas make_atlas() gives in memory, with the
// same texel topology and sample positions; a folder with a file missing, malformed or
// disagreeing with the other is refused with an InputError naming the file and the fault.

#include <rectatlas/chart/border_table.h>
#include <rectatlas/io/read.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "atlas_folder.h"
#include "cli_runner.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::read_all;
using test::shell_quote;

void write_all(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// `rectatlas atlas MESH -o DIR --resolution N FLAGS` and make_atlas() with `options` (the same
// as FLAGS) on the mesh as the CLI reads it.
AtlasResult atlas_both_ways(const fs::path& mesh_file, int resolution, const fs::path& dir,
                            const std::string& flags = {}, AtlasOptions options = {}) {
  const test::CliRun run =
      test::run_cli("-q atlas " + shell_quote(mesh_file) + " -o " + shell_quote(dir) +
                    " --resolution " + std::to_string(resolution) + flags);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  options.chart.resolution = resolution;
  return make_atlas(io::read_mesh(mesh_file.string()).mesh, options);
}

bool same_run(const chart::BorderRun& a, const chart::BorderRun& b) {
  return a.side == b.side && a.begin == b.begin && a.texels == b.texels && a.segment == b.segment &&
         a.neighbour == b.neighbour && a.neighbour_side == b.neighbour_side &&
         a.neighbour_begin == b.neighbour_begin && a.reversed == b.reversed;
}

void expect_same_topology(const pde::TexelTopology& a, const pde::TexelTopology& b) {
  EXPECT_EQ(a.first_local, b.first_local);
  EXPECT_EQ(a.sample_of_local, b.sample_of_local);
  EXPECT_EQ(a.owner, b.owner);
  EXPECT_EQ(a.copies, b.copies);
  EXPECT_EQ(a.on_boundary, b.on_boundary);
  EXPECT_EQ(a.extraordinary, b.extraordinary);
  EXPECT_EQ(a.boundary_extraordinary, b.boundary_extraordinary);
  ASSERT_EQ(a.stars.size(), b.stars.size());
  for (std::size_t s = 0; s < a.stars.size(); ++s) {
    const pde::CornerStar &x = a.stars[s], &y = b.stars[s];
    EXPECT_EQ(x.sample, y.sample);
    EXPECT_EQ(x.valence, y.valence);
    EXPECT_EQ(x.boundary, y.boundary);
    ASSERT_EQ(x.charts.size(), y.charts.size()) << "star " << s;
    for (std::size_t i = 0; i < x.charts.size(); ++i) {
      EXPECT_EQ(x.charts[i].chart, y.charts[i].chart);
      EXPECT_EQ(x.charts[i].at, y.charts[i].at);
      EXPECT_EQ(x.charts[i].quadrants, y.charts[i].quadrants);
    }
  }
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    ASSERT_EQ(a.runs[k].size(), b.runs[k].size());
    for (std::size_t i = 0; i < a.runs[k].size(); ++i) {
      EXPECT_TRUE(same_run(a.runs[k][i].run, b.runs[k][i].run)) << "chart " << k << " run " << i;
      EXPECT_EQ(a.runs[k][i].to_neighbour.turns, b.runs[k][i].to_neighbour.turns);
      EXPECT_EQ(a.runs[k][i].to_neighbour.offset, b.runs[k][i].to_neighbour.offset);
    }
  }
}

// What the comparison measured, for the messages.
struct RoundTrip {
  double max_uv_error = 0.0;        // texels
  double max_position_error = 0.0;  // surface units, over every sample and halo
  std::size_t samples = 0;
  std::size_t seams = 0;  // segments between a chart and itself
};

// The folder read back against the atlas made in memory (void, for gtest's ASSERT_*).
void expect_round_trip(const AtlasResult& made, const cli::AtlasFolder& read,
                       std::size_t input_vertices, RoundTrip& rt) {
  const chart::ChartSet &a = made.charts, &b = read.charts;
  EXPECT_EQ(read.input_vertices, input_vertices);
  EXPECT_EQ(chart::check_chart_set(b), "");
  EXPECT_EQ(atlas::check_atlas(b.rectangles, read.atlas), "");
  // Vertices as written: the same positions, bit for bit, in the same order.
  EXPECT_EQ(a.mesh.num_vertices(), b.mesh.num_vertices());
  for (Vertex v : a.mesh.vertices())
    if (v.idx() < b.mesh.num_vertices()) {
      EXPECT_EQ(a.mesh.position(v), b.mesh.position(v));
    }
  // The writer puts faces chart by chart (a stable sort): face i of the file is order[i].
  EXPECT_EQ(a.mesh.num_faces(), b.mesh.num_faces());
  std::vector<Index> order(a.mesh.num_faces());
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Index x, Index y) {
    return a.clustering.face_cluster[x] < a.clustering.face_cluster[y];
  });
  for (std::size_t i = 0; i < std::min(order.size(), b.mesh.num_faces()); ++i) {
    const Face fa(order[i]), fb(static_cast<Index>(i));
    EXPECT_EQ(a.clustering.face_cluster[fa.idx()], b.clustering.face_cluster[fb.idx()]);
    const auto va = a.mesh.vertices(fa), vb = b.mesh.vertices(fb);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_EQ(va[c], vb[c]) << "face " << i;
      rt.max_uv_error =
          std::max(rt.max_uv_error,
                   (a.corner_uv[fa.idx()][c] - b.corner_uv[fb.idx()][c]).lpNorm<Eigen::Infinity>());
    }
  }
  EXPECT_LT(rt.max_uv_error, 1e-10);
  EXPECT_EQ(a.gamma, b.gamma);
  // Rectangles, corners and segments (half-edges differ as handles: compare their vertices).
  ASSERT_EQ(a.rectangles.size(), b.rectangles.size());
  for (std::size_t k = 0; k < a.rectangles.size(); ++k) {
    EXPECT_EQ(a.rectangles[k].width, b.rectangles[k].width) << "chart " << k;
    EXPECT_EQ(a.rectangles[k].height, b.rectangles[k].height) << "chart " << k;
    EXPECT_EQ(a.rectangles[k].corners, b.rectangles[k].corners) << "chart " << k;
    EXPECT_EQ(a.rectangles[k].corner_step, b.rectangles[k].corner_step) << "chart " << k;
  }
  ASSERT_EQ(a.borders.segments.size(), b.borders.segments.size());
  for (std::size_t s = 0; s < a.borders.segments.size(); ++s) {
    const chart::Segment &x = a.borders.segments[s], &y = b.borders.segments[s];
    EXPECT_EQ(x.chart, y.chart) << "segment " << s;
    EXPECT_EQ(x.other_chart, y.other_chart) << "segment " << s;
    EXPECT_EQ(x.texels, y.texels) << "segment " << s;
    EXPECT_EQ(x.start, y.start) << "segment " << s;
    EXPECT_EQ(x.end, y.end) << "segment " << s;
    EXPECT_EQ(x.halfedges.size(), y.halfedges.size()) << "segment " << s;
    // make_atlas() measured it on the positions snapped to 2^-32 of the unit cube
    // (docs/atlas.md, "The frame the pipeline computes in"); mesh.obj has the exact ones.
    EXPECT_NEAR(x.length, y.length, 1e-8 * std::max(1.0, x.length)) << "segment " << s;
  }
  ASSERT_EQ(a.borders.loops.size(), b.borders.loops.size());
  for (std::size_t k = 0; k < a.borders.loops.size(); ++k) {
    ASSERT_EQ(a.borders.loops[k].size(), b.borders.loops[k].size()) << "chart " << k;
    for (std::size_t i = 0; i < a.borders.loops[k].size(); ++i) {
      EXPECT_EQ(a.borders.loops[k][i].segment, b.borders.loops[k][i].segment) << "chart " << k;
      EXPECT_EQ(a.borders.loops[k][i].reversed, b.borders.loops[k][i].reversed) << "chart " << k;
    }
  }
  const chart::BorderTable ta = chart::border_table(a), tb = chart::border_table(b);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t k = 0; k < ta.size(); ++k) {
    ASSERT_EQ(ta[k].size(), tb[k].size()) << "chart " << k;
    for (std::size_t i = 0; i < ta[k].size(); ++i)
      EXPECT_TRUE(same_run(ta[k][i], tb[k][i])) << "chart " << k << " run " << i;
  }
  for (const chart::Segment& x : b.borders.segments) rt.seams += x.chart == x.other_chart ? 1 : 0;
  EXPECT_EQ(made.atlas.width, read.atlas.width);
  EXPECT_EQ(made.atlas.height, read.atlas.height);
  ASSERT_EQ(made.atlas.charts.size(), read.atlas.charts.size());
  for (std::size_t k = 0; k < made.atlas.charts.size(); ++k) {
    EXPECT_EQ(made.atlas.charts[k].x, read.atlas.charts[k].x);
    EXPECT_EQ(made.atlas.charts[k].y, read.atlas.charts[k].y);
    EXPECT_EQ(made.atlas.charts[k].rotated, read.atlas.charts[k].rotated);
  }

  // The chart grids: the same topology exactly, the same sample positions to rounding.
  const pde::ChartGrids ga = pde::make_chart_grids(a, made.atlas);
  const pde::ChartGrids gb = pde::make_chart_grids(b, read.atlas);
  expect_same_topology(ga.topology, gb.topology);
  rt.samples = ga.topology.num_samples();
  EXPECT_EQ(ga.positions.values.size(), gb.positions.values.size());
  for (std::size_t i = 0; i < std::min(ga.positions.values.size(), gb.positions.values.size());
       ++i) {
    const Eigen::Vector3d &p = ga.positions.values[i], &q = gb.positions.values[i];
    if (p.hasNaN() || q.hasNaN()) {
      EXPECT_EQ(p.hasNaN(), q.hasNaN()) << "sample " << i;
      continue;
    }
    rt.max_position_error = std::max(rt.max_position_error, (p - q).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(rt.max_position_error, 1e-12);
}

TEST(AtlasFolder, ACylinderWithBoundaryComesBack) {
  const fs::path dir = test::scratch_dir("atlas_folder_cylinder");
  const fs::path mesh_file = dir / "cylinder.obj";
  io::write_obj(mesh_file.string(), shapes::cylinder(48, 16, 1.0, 2.0));
  const AtlasResult made = atlas_both_ways(mesh_file, 96, dir / "atlas");
  const cli::AtlasFolder read = cli::read_atlas_folder(dir / "atlas");
  RoundTrip rt;
  expect_round_trip(made, read, io::read_mesh(mesh_file.string()).mesh.num_vertices(), rt);
  RecordProperty("max_uv_error", std::to_string(rt.max_uv_error));
  RecordProperty("max_position_error", std::to_string(rt.max_position_error));
  std::printf(
      "cylinder: %zu charts, %zu seams, %zu samples, UV error %.3g texels, position error %.3g\n",
      read.charts.rectangles.size(), rt.seams, rt.samples, rt.max_uv_error, rt.max_position_error);
  fs::remove_all(dir);
}

// Large charts grown through seams (the paper's case 1): charts border themselves, and each
// seam's two sides are one segment of the same chart.
TEST(AtlasFolder, ATorusWithSeamsComesBack) {
  const fs::path dir = test::scratch_dir("atlas_folder_torus");
  const fs::path mesh_file = dir / "torus.obj";
  io::write_obj(mesh_file.string(), shapes::torus(48, 24, 1.0, 0.4));
  AtlasOptions o;
  o.cluster.seam_fallback = true;
  o.cluster.max_chart_radius = 0.3;
  const AtlasResult made =
      atlas_both_ways(mesh_file, 64, dir / "atlas", " --seam-fallback --chart-size 0.3", o);
  const cli::AtlasFolder read = cli::read_atlas_folder(dir / "atlas");
  RoundTrip rt;
  expect_round_trip(made, read, io::read_mesh(mesh_file.string()).mesh.num_vertices(), rt);
  EXPECT_GT(rt.seams, 0U);
  std::printf(
      "torus: %zu charts, %zu seams, %zu samples, UV error %.3g texels, position error %.3g\n",
      read.charts.rectangles.size(), rt.seams, rt.samples, rt.max_uv_error, rt.max_position_error);
  fs::remove_all(dir);
}

TEST(AtlasFolder, SpotComesBack) {
  const fs::path dir = test::scratch_dir("atlas_folder_spot");
  const fs::path spot = fs::path(RECTATLAS_SHARED_MESHES) / "spot.obj";
  const int resolution = RECTATLAS_TEST_ASAN ? 64 : 128;
  const AtlasResult made = atlas_both_ways(spot, resolution, dir / "atlas");
  const cli::AtlasFolder read = cli::read_atlas_folder(dir / "atlas");
  // The input's vertices come first in mesh.obj; atlas.json's "input" says how many.
  const std::size_t input = io::read_mesh(spot.string()).mesh.num_vertices();
  RoundTrip rt;
  expect_round_trip(made, read, input, rt);
  std::printf(
      "spot: %zu charts, %zu seams, %zu samples, UV error %.3g texels, position error %.3g\n",
      read.charts.rectangles.size(), rt.seams, rt.samples, rt.max_uv_error, rt.max_position_error);
  fs::remove_all(dir);
}

// One good folder (a cylinder's atlas), copied and broken by each test.
class AtlasFolderRefusal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    good_ = new fs::path(test::scratch_dir("atlas_folder_good"));
    const fs::path mesh_file = *good_ / "cylinder.obj";
    io::write_obj(mesh_file.string(), shapes::cylinder(24, 8, 1.0, 2.0));
    const test::CliRun run = test::run_cli("-q atlas " + shell_quote(mesh_file) + " -o " +
                                           shell_quote(*good_ / "atlas") + " --resolution 64");
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*good_, ec);
    delete good_;
  }
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::scratch_dir(std::string("atlas_folder_") + info->name());
    fs::copy(*good_ / "atlas", dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  json atlas_json() const { return json::parse(read_all(dir_ / "atlas.json")); }
  void write_json(const json& j) const { write_all(dir_ / "atlas.json", j.dump(2)); }
  // The reader refuses the folder with one line that holds every fragment.
  void expect_refused(const std::vector<std::string>& fragments) const {
    try {
      cli::read_atlas_folder(dir_);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
    }
  }

  static fs::path* good_;
  fs::path dir_;
};

fs::path* AtlasFolderRefusal::good_ = nullptr;

TEST_F(AtlasFolderRefusal, TheGoodFolderIsRead) {
  const cli::AtlasFolder read = cli::read_atlas_folder(dir_);
  EXPECT_EQ(read.charts.rectangles.size(), atlas_json()["charts"].size());
  // An open cylinder of 24 x 8 quads has 24 x 9 vertices; Phase II inserts more after them.
  EXPECT_EQ(read.input_vertices, 24U * 9U);
  EXPECT_GE(read.charts.mesh.num_vertices(), read.input_vertices);
  EXPECT_GE(read.charts.mesh.num_faces(), 24U * 8U * 2U);
  EXPECT_EQ(read.report["format"], "rectatlas-atlas");
}

TEST_F(AtlasFolderRefusal, AMissingFile) {
  fs::remove(dir_ / "mesh.obj");
  expect_refused({(dir_ / "mesh.obj").string() + ": is missing"});
  fs::remove(dir_ / "atlas.json");
  expect_refused({(dir_ / "atlas.json").string() + ": is missing"});
}

TEST_F(AtlasFolderRefusal, NotAFolder) {
  fs::remove_all(dir_);
  expect_refused({dir_.string() + ": is not a folder"});
}

TEST_F(AtlasFolderRefusal, TruncatedJson) {
  const std::string text = read_all(dir_ / "atlas.json");
  write_all(dir_ / "atlas.json", text.substr(0, text.size() / 2));
  expect_refused({"atlas.json: not JSON: parse error"});
}

TEST_F(AtlasFolderRefusal, WrongFormatOrVersion) {
  json j = atlas_json();
  j["format"] = "rectatlas-clusters";
  write_json(j);
  expect_refused({"atlas.json: \"format\" is \"rectatlas-clusters\", not \"rectatlas-atlas\""});
  j["format"] = "rectatlas-atlas";
  j["version"] = 2;
  write_json(j);
  expect_refused({"atlas.json: \"version\" is 2; this rectatlas reads version 1"});
}

TEST_F(AtlasFolderRefusal, AMissingKeyOrAWrongType) {
  const json good = atlas_json();
  json j = good;
  j["charts"][1].erase("h");
  write_json(j);
  expect_refused({"atlas.json: chart 1: \"h\" is missing"});
  j = good;
  j["charts"][2]["w"] = "12";
  write_json(j);
  expect_refused({"atlas.json: chart 2: \"w\" is \"12\", not an integer"});
  j = good;
  for (json& run : j["borders"][0])
    if (!run["neighbour"].is_null()) {
      run["reversed"] = 1;
      break;
    }
  write_json(j);
  expect_refused(
      {"atlas.json: \"borders\" of chart 0, run ", ": \"reversed\" is 1, not true or false"});
  j = good;
  j["segments"][0]["other_chart"] = 1000000;
  write_json(j);
  expect_refused({"atlas.json: segment 0: \"other_chart\" is 1000000, but there are "});
  j = good;
  j.erase("segments");
  write_json(j);
  expect_refused({"atlas.json: \"segments\" is missing"});
  j = good;
  j["gamma"] = -1.0;
  write_json(j);
  expect_refused({"atlas.json: \"gamma\" is -1, not a positive number"});
}

TEST_F(AtlasFolderRefusal, AChartWidthThatItsUvsDoNotSpan) {
  json j = atlas_json();
  const std::int64_t w = j["charts"][0]["w"].get<std::int64_t>();
  j["charts"][0]["w"] = w + 2;
  write_json(j);
  expect_refused({"atlas.json: chart 0: \"w\" is " + std::to_string(w + 2) + " but its UVs span " +
                  std::to_string(w) + " texels"});
}

TEST_F(AtlasFolderRefusal, ADroppedBorderRun) {
  json j = atlas_json();
  json& runs = j["borders"][0];
  ASSERT_GE(runs.size(), 2U);
  const json dropped = runs[1];
  runs.erase(runs.begin() + 1);
  write_json(j);
  expect_refused({"atlas.json: chart 0: \"borders\" has no run " +
                      dropped["side"].get<std::string>() + " " +
                      std::to_string(dropped["begin"].get<std::int64_t>()),
                  "which mesh.obj's border has"});
}

TEST_F(AtlasFolderRefusal, AFlippedRunDirection) {
  json j = atlas_json();
  for (json& run : j["borders"][0])
    if (!run["neighbour"].is_null()) {
      run["reversed"] = !run["reversed"].get<bool>();
      break;
    }
  write_json(j);
  expect_refused({"atlas.json: chart 0: run ", "of \"borders\" is ", "but mesh.obj gives"});
}

TEST_F(AtlasFolderRefusal, AWrongSegmentEdgeCount) {
  json j = atlas_json();
  j["segments"][3]["edges"] = j["segments"][3]["edges"].get<int>() + 1;
  write_json(j);
  expect_refused({"atlas.json: segment 3: \"edges\" is"});
}

TEST_F(AtlasFolderRefusal, MoreChartsThanGroups) {
  json j = atlas_json();
  json extra = j["charts"].back();
  const std::size_t n = j["charts"].size();
  extra["id"] = n;
  j["charts"].push_back(extra);
  j["borders"].push_back(json::array());
  write_json(j);
  expect_refused({"atlas.json: \"charts\" lists " + std::to_string(n + 1) +
                  " charts, but mesh.obj has no g chart_" + std::to_string(n)});
}

TEST_F(AtlasFolderRefusal, FewerGroupsThanCharts) {
  const std::size_t n = atlas_json()["charts"].size();
  std::string obj = read_all(dir_ / "mesh.obj");
  const std::string last = "\ng chart_" + std::to_string(n - 1) + "\n";
  const std::size_t at = obj.find(last);
  ASSERT_NE(at, std::string::npos);
  obj.replace(at, last.size(), "\ng chart_" + std::to_string(n - 2) + "\n");
  write_all(dir_ / "mesh.obj", obj);
  expect_refused({"atlas.json: \"charts\" lists " + std::to_string(n) +
                  " charts, but mesh.obj has no g chart_" + std::to_string(n - 1)});
}

TEST_F(AtlasFolderRefusal, AMeshObjThatIsNotAnAtlas) {
  std::string obj = read_all(dir_ / "mesh.obj");
  const std::size_t at = obj.find("\ng chart_0\n");
  ASSERT_NE(at, std::string::npos);
  obj.replace(at, 11, "\ng walls\n");
  write_all(dir_ / "mesh.obj", obj);
  expect_refused({"mesh.obj: face 1: is in group \"walls\", not in a g chart_k"});
}

TEST_F(AtlasFolderRefusal, AMovedVertex) {
  // The first vt of mesh.obj moved half a texel along the texture's x.
  json j = atlas_json();
  std::string obj = read_all(dir_ / "mesh.obj");
  const std::size_t at = obj.find("\nvt ");
  ASSERT_NE(at, std::string::npos);
  const std::size_t eol = obj.find('\n', at + 1);
  std::istringstream line(obj.substr(at + 4, eol - at - 4));
  double u = 0.0, v = 0.0;
  line >> u >> v;
  const double width = j["textures"][0]["width"].get<double>();
  std::ostringstream moved;
  moved.precision(17);
  moved << "\nvt " << u + 0.5 / width << " " << v;
  obj.replace(at, eol - at, moved.str());
  write_all(dir_ / "mesh.obj", obj);
  try {
    cli::read_atlas_folder(dir_);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    // The first vt is a corner of chart 0 (a rotated one here): its span grows by half a texel.
    EXPECT_NE(what.find("atlas.json: chart 0: \""), std::string::npos) << what;
    EXPECT_NE(what.find("but its UVs span"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rectatlas
