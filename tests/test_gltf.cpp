// The glTF 2.0 binary writer: read back with tinygltf, and checked by the Khronos validator.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/atlas/geometry_image.h>
#include <rectatlas/atlas/texture.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>
#include <rectatlas/writers/glb.h>

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <filesystem>
#include <set>
#include <tuple>

#include "gltf_validator.h"
#include "helpers.h"

namespace rectatlas {
namespace {

namespace fs = std::filesystem;

// A small chart set with its atlas and texture, made once per test process.
struct Written {
  chart::ChartSet cs;
  atlas::Atlas atlas;
  render::Image texture;
};

const Written& written() {
  static const Written w = [] {
    const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, 2000);
    chart::ChartOptions o;
    o.resolution = 128;
    Written out;
    out.cs = chart::parameterize(mesh, cluster::cluster(mesh), o);
    out.atlas = atlas::pack(out.cs.rectangles);
    out.texture =
        atlas::bake_checker_texture(out.cs, out.atlas, atlas::sample_geometry(out.cs, out.atlas));
    return out;
  }();
  return w;
}

// A GLB of written(), in a file of this process that the destructor removes.
struct TempGlb {
  fs::path path = test::scratch_dir("gltf") / "mesh.glb";
  TempGlb() {
    const Written& w = written();
    io::write_glb(path.string(), w.cs, w.atlas, w.texture);
  }
  TempGlb(const TempGlb&) = delete;
  TempGlb& operator=(const TempGlb&) = delete;
  ~TempGlb() {
    std::error_code ec;
    fs::remove_all(path.parent_path(), ec);
  }
};

// The elements of an accessor, tightly packed, as T.
template <class T>
std::vector<T> read_accessor(const tinygltf::Model& model, int index, int components) {
  const tinygltf::Accessor& a = model.accessors.at(static_cast<std::size_t>(index));
  const tinygltf::BufferView& v = model.bufferViews.at(static_cast<std::size_t>(a.bufferView));
  const std::vector<unsigned char>& data =
      model.buffers.at(static_cast<std::size_t>(v.buffer)).data;
  const std::size_t bytes = a.count * static_cast<std::size_t>(components) * sizeof(T);
  EXPECT_LE(a.byteOffset + bytes, v.byteLength);
  EXPECT_LE(v.byteOffset + v.byteLength, data.size());
  std::vector<T> out(a.count * static_cast<std::size_t>(components));
  std::memcpy(out.data(), data.data() + v.byteOffset + a.byteOffset, bytes);
  return out;
}

TEST(Gltf, ReadsBackWithTheMeshTheAtlasUvsAndTheTexture) {
  const Written& w = written();
  const TempGlb glb;
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, glb.path.string())) << err;
  EXPECT_EQ(model.asset.version, "2.0");
  ASSERT_EQ(model.meshes.size(), 1U);
  ASSERT_EQ(model.meshes[0].primitives.size(), 1U);
  const tinygltf::Primitive& prim = model.meshes[0].primitives[0];
  EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
  ASSERT_EQ(prim.attributes.count("POSITION"), 1U);
  ASSERT_EQ(prim.attributes.count("NORMAL"), 1U);
  ASSERT_EQ(prim.attributes.count("TEXCOORD_0"), 1U);

  const std::vector<float> pos = read_accessor<float>(model, prim.attributes.at("POSITION"), 3);
  const std::vector<float> nrm = read_accessor<float>(model, prim.attributes.at("NORMAL"), 3);
  const std::vector<float> tex = read_accessor<float>(model, prim.attributes.at("TEXCOORD_0"), 2);
  const std::vector<std::uint32_t> idx = read_accessor<std::uint32_t>(model, prim.indices, 1);
  const std::size_t nv = pos.size() / 3;
  const Mesh& mesh = w.cs.mesh;
  ASSERT_EQ(idx.size(), 3 * mesh.num_faces());

  // POSITION's bounds are those of the stored floats.
  const tinygltf::Accessor& pa =
      model.accessors[static_cast<std::size_t>(prim.attributes.at("POSITION"))];
  ASSERT_EQ(pa.minValues.size(), 3U);
  ASSERT_EQ(pa.maxValues.size(), 3U);
  for (std::size_t a = 0; a < 3; ++a) {
    float lo = pos[a], hi = pos[a];
    for (std::size_t i = 0; i < nv; ++i) {
      lo = std::min(lo, pos[3 * i + a]);
      hi = std::max(hi, pos[3 * i + a]);
    }
    EXPECT_EQ(pa.minValues[a], static_cast<double>(lo));
    EXPECT_EQ(pa.maxValues[a], static_cast<double>(hi));
  }

  // Triangle t is the t-th face in chart order; its corners carry the mesh's positions and the
  // atlas UVs with v counted from the top.
  std::vector<Face> order;
  for (Face f : mesh.faces()) order.push_back(f);
  std::stable_sort(order.begin(), order.end(), [&](Face a, Face b) {
    return w.cs.clustering.face_cluster[a.idx()] < w.cs.clustering.face_cluster[b.idx()];
  });
  const auto uv = atlas::atlas_uv(w.cs, w.atlas);
  std::set<std::tuple<Index, std::uint64_t, std::uint64_t>> distinct;
  for (std::size_t t = 0; t < order.size(); ++t) {
    const Face f = order[t];
    const auto vs = mesh.vertices(f);
    for (std::size_t c = 0; c < 3; ++c) {
      const std::uint32_t i = idx[3 * t + c];
      ASSERT_LT(i, nv);
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(pos[3 * i + static_cast<std::size_t>(a)],
                  static_cast<float>(mesh.position(vs[c])[a]));
      EXPECT_EQ(tex[2 * i], static_cast<float>(uv[f.idx()][c].x()));
      EXPECT_EQ(tex[2 * i + 1], static_cast<float>(1.0 - uv[f.idx()][c].y()));
      distinct.insert({vs[c].idx(), std::bit_cast<std::uint64_t>(uv[f.idx()][c].x()),
                       std::bit_cast<std::uint64_t>(uv[f.idx()][c].y())});
    }
  }
  EXPECT_EQ(nv, distinct.size());      // one vertex per (mesh vertex, atlas UV), as in mesh.obj
  EXPECT_GT(nv, mesh.num_vertices());  // border vertices appear once per chart
  for (std::size_t i = 0; i < nv; ++i)
    EXPECT_NEAR(std::hypot(nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]), 1.0, 1e-6);

  // The embedded PNG decodes to the texture, byte for byte.
  ASSERT_EQ(model.images.size(), 1U);
  const tinygltf::Image& image = model.images[0];
  EXPECT_EQ(image.mimeType, "image/png");
  EXPECT_EQ(image.width, w.texture.width);
  EXPECT_EQ(image.height, w.texture.height);
  ASSERT_EQ(image.component, 4);
  EXPECT_EQ(image.image, w.texture.rgba);
  ASSERT_EQ(model.materials.size(), 1U);
  EXPECT_EQ(model.materials[0].pbrMetallicRoughness.baseColorTexture.index, 0);
  ASSERT_EQ(model.textures.size(), 1U);
  EXPECT_EQ(model.textures[0].source, 0);
}

TEST(Gltf, PassesTheKhronosValidator) {
  if (const std::string why = test::gltf_validator_missing(); !why.empty()) GTEST_SKIP() << why;
  const TempGlb glb;
  const test::ValidatorRun run = test::run_gltf_validator(glb.path.string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("\"errors\":0"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("\"warnings\":0"), std::string::npos) << run.output;
}

TEST(Glb, RejectsATextureOfAnotherSizeAndSeveralTextures) {
  const Written& w = written();
  const fs::path path = test::scratch_dir("gltf_bad") / "mesh.glb";
  EXPECT_THROW(io::write_glb(path.string(), w.cs, w.atlas, render::Image(4, 4)), UsageError);
  atlas::Atlas two = w.atlas;
  two.textures = {{w.atlas.width, w.atlas.height}, {w.atlas.width, w.atlas.height}};
  EXPECT_THROW(io::write_glb(path.string(), w.cs, two, w.texture), UsageError);
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace rectatlas
