// End to end: `rectatlas atlas --geometry-image --glb` writes positions.exr, normals.exr and
// mesh.glb, read back here as a user would (tinyexr, tinygltf, a small OBJ parser) and checked
// against atlas.json and mesh.obj.

#include <rectatlas/io/write.h>
#include <rectatlas/mesh/shapes.h>

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <tinyexr.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "atlas_checker.h"
#include "cli_runner.h"
#include "exr_reader.h"
#include "gltf_validator.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("atlas_outputs_" + name); }

// (x, y, z, u, v) of a vertex with v counted from the top, all as the 32-bit floats a GLB holds.
using Corner = std::array<float, 5>;

// Every face corner of mesh.obj (read by the test checker's OBJ reader), its vt turned to
// glTF's orientation.
std::multiset<Corner> obj_corners(const fs::path& path, std::size_t& faces) {
  const test::Obj obj = test::read_obj(path.string());
  for (const std::string& p : obj.problems) ADD_FAILURE() << path << ": " << p;
  std::multiset<Corner> out;
  faces = obj.f.size();
  for (const auto& face : obj.f)
    for (const test::Corner& c : face) {
      const auto& p = obj.v.at(static_cast<std::size_t>(c.v));
      const auto& t = obj.vt.at(static_cast<std::size_t>(c.t));
      out.insert({static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]),
                  static_cast<float>(t[0]), static_cast<float>(1.0 - t[1])});
    }
  return out;
}

std::multiset<Corner> glb_corners(const fs::path& path, std::size_t& triangles) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  std::multiset<Corner> out;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, path.string())) {
    ADD_FAILURE() << path << ": " << err;
    return out;
  }
  const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
  const auto data = [&](int accessor) {
    const tinygltf::Accessor& a = model.accessors.at(static_cast<std::size_t>(accessor));
    const tinygltf::BufferView& b = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
    return model.buffers.at(0).data.data() + b.byteOffset + a.byteOffset;
  };
  const auto* pos = reinterpret_cast<const float*>(data(prim.attributes.at("POSITION")));
  const auto* uv = reinterpret_cast<const float*>(data(prim.attributes.at("TEXCOORD_0")));
  const auto* idx = reinterpret_cast<const std::uint32_t*>(data(prim.indices));
  const std::size_t n = model.accessors.at(static_cast<std::size_t>(prim.indices)).count;
  triangles = n / 3;
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t i = idx[c];
    out.insert({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], uv[2 * i], uv[2 * i + 1]});
  }
  return out;
}

// One CLI run per process on a 3000-face creature, shared by the tests below; the destructor
// removes its folder.
struct CreatureRun {
  fs::path dir = scratch("creature");
  fs::path out = dir / "out";
  test::CliRun run;
  CreatureRun() {
    const fs::path input = dir / "creature.obj";
    io::write_obj(input.string(), shapes::make_shape(shapes::Shape::kCreature, 3000));
    run = test::run_cli("-q atlas '" + input.string() + "' -o '" + out.string() +
                        "' --resolution 128 --geometry-image --glb");
  }
  CreatureRun(const CreatureRun&) = delete;
  CreatureRun& operator=(const CreatureRun&) = delete;
  ~CreatureRun() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const CreatureRun& creature() {
  static const CreatureRun run;
  return run;
}

TEST(AtlasOutputs, GeometryImagesAndGlbOfTheCreature) {
  const CreatureRun& creature_run = creature();
  const test::CliRun& run = creature_run.run;
  const fs::path& out = creature_run.out;
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("positions.exr, normals.exr, mesh.glb"), std::string::npos)
      << run.output;

  nlohmann::json report;
  std::ifstream(out / "atlas.json") >> report;
  const int W = report["width"].get<int>(), H = report["height"].get<int>();
  std::size_t samples = 0;
  for (const auto& c : report["charts"])
    samples += (c["w"].get<std::size_t>() + 1) * (c["h"].get<std::size_t>() + 1);

  const test::Exr positions = test::load_exr(out / "positions.exr");
  const test::Exr normals = test::load_exr(out / "normals.exr");
  ASSERT_EQ(positions.width, W);
  ASSERT_EQ(positions.height, H);
  ASSERT_EQ(normals.width, W);
  ASSERT_EQ(normals.height, H);
  std::size_t covered = 0;
  for (std::size_t p = 0; p < static_cast<std::size_t>(W) * H; ++p) {
    const float* x = &positions.rgba[4 * p];
    const float* n = &normals.rgba[4 * p];
    EXPECT_EQ(x[3], n[3]);
    if (x[3] == 0.0F) {
      EXPECT_EQ(x[0], 0.0F);
      continue;
    }
    EXPECT_EQ(x[3], 1.0F);
    ++covered;
    EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
    // The creature lies within a few units of the origin.
    EXPECT_LT(std::abs(x[0]) + std::abs(x[1]) + std::abs(x[2]), 20.0F);
  }
  EXPECT_EQ(covered, samples);

  std::size_t obj_faces = 0, glb_triangles = 0;
  const std::multiset<Corner> from_obj = obj_corners(out / "mesh.obj", obj_faces);
  const std::multiset<Corner> from_glb = glb_corners(out / "mesh.glb", glb_triangles);
  EXPECT_EQ(glb_triangles, obj_faces);
  EXPECT_GT(obj_faces, 2500U);
  EXPECT_TRUE(from_obj == from_glb) << "mesh.glb's corners differ from mesh.obj's";
}

TEST(AtlasOutputs, GlbOfTheCreaturePassesTheKhronosValidator) {
  if (const std::string why = test::gltf_validator_missing(); !why.empty()) GTEST_SKIP() << why;
  const CreatureRun& creature_run = creature();
  ASSERT_EQ(creature_run.run.exit_code, 0) << creature_run.run.output;
  const test::ValidatorRun v = test::run_gltf_validator((creature_run.out / "mesh.glb").string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("\"errors\":0"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("\"warnings\":0"), std::string::npos) << v.output;
}

TEST(AtlasOutputs, NoGeometryImagesOrGlbUnlessAsked) {
  const fs::path dir = scratch("plain");
  const fs::path input = dir / "cube.obj";
  io::write_obj(input.string(), shapes::cube(2));
  const fs::path out = dir / "out";
  const test::CliRun run =
      test::run_cli("-q atlas '" + input.string() + "' -o '" + out.string() + "' --resolution 64");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(out / "preview.png"));
  for (const char* f : {"positions.exr", "normals.exr", "mesh.glb"})
    EXPECT_FALSE(fs::exists(out / f)) << f;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rectatlas
