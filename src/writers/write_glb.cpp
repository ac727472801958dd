// glTF 2.0 binary output through tinygltf: the output mesh with the baked texture embedded.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/writers/glb.h>

#include <fmt/format.h>

#include <tiny_gltf.h>

#include <array>
#include <bit>
#include <limits>
#include <sstream>
#include <unordered_map>

#include <rectatlas/io/atomic_file.h>

namespace rectatlas::io {
namespace {

// The vertices of the output: one per (mesh vertex, atlas UV), as mesh.obj writes them.
struct SplitMesh {
  std::vector<float> positions;  // 3 per vertex
  std::vector<float> normals;    // 3 per vertex
  std::vector<float> texcoords;  // 2 per vertex, glTF orientation (v from the top)
  std::vector<std::uint32_t> indices;
};

struct CornerKey {
  Index vertex;
  std::uint64_t u, v;  // bit patterns of the atlas UV
  bool operator==(const CornerKey&) const = default;
};

struct CornerHash {
  std::size_t operator()(const CornerKey& k) const {
    std::uint64_t h = k.vertex;
    for (const std::uint64_t x : {k.u, k.v}) h = (h ^ x) * 0x9E3779B97F4A7C15ULL + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

SplitMesh split(const chart::ChartSet& cs, const atlas::Atlas& atlas) {
  const Mesh& mesh = cs.mesh;
  const std::vector<std::array<Eigen::Vector2d, 3>> uv = atlas::atlas_uv(cs, atlas);
  const std::vector<Eigen::Vector3d> vn = mesh::vertex_normals(mesh);
  // Faces grouped by chart, in face order inside each chart (a counting sort).
  std::vector<std::size_t> first(cs.rectangles.size() + 1, 0);
  for (Face f : mesh.faces()) ++first[cs.clustering.face_cluster[f.idx()] + 1];
  for (std::size_t k = 1; k < first.size(); ++k) first[k] += first[k - 1];
  std::vector<Face> order(mesh.num_faces());
  for (Face f : mesh.faces()) order[first[cs.clustering.face_cluster[f.idx()]]++] = f;

  SplitMesh out;
  std::unordered_map<CornerKey, std::uint32_t, CornerHash> index;
  index.reserve(mesh.num_faces() * 3 / 2);
  for (Face f : order) {
    const auto vs = mesh.vertices(f);
    for (std::size_t c = 0; c < 3; ++c) {
      const Eigen::Vector2d& t = uv[f.idx()][c];
      const CornerKey key{vs[c].idx(), std::bit_cast<std::uint64_t>(t.x()),
                          std::bit_cast<std::uint64_t>(t.y())};
      const auto [it, added] = index.try_emplace(key, 0);
      if (added) {
        if (out.positions.size() / 3 >= std::numeric_limits<std::uint32_t>::max())
          throw UsageError("glb: the mesh has more vertices than uint32 indices can address");
        it->second = static_cast<std::uint32_t>(out.positions.size() / 3);
        Eigen::Vector3d n = vn[vs[c].idx()];
        // A vanishing vertex normal (opposite faces cancelling) would fail validation.
        if (!(n.norm() > 0.5)) n = mesh::face_normal(mesh, f);
        if (!(n.norm() > 0.5)) n = Eigen::Vector3d::UnitZ();
        const Eigen::Vector3f nf = n.cast<float>().normalized();
        const Eigen::Vector3d& p = mesh.position(vs[c]);
        for (int a = 0; a < 3; ++a) {
          out.positions.push_back(static_cast<float>(p[a]));
          out.normals.push_back(nf[a]);
        }
        out.texcoords.push_back(static_cast<float>(t.x()));
        out.texcoords.push_back(static_cast<float>(1.0 - t.y()));
      }
      out.indices.push_back(it->second);
    }
  }
  return out;
}

// Appends bytes to the buffer at a 4-byte boundary and adds a view of them.
int add_view(tinygltf::Model& model, const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& buffer = model.buffers[0].data;
  buffer.resize((buffer.size() + 3) & ~std::size_t{3}, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), p, p + bytes);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& model, int view, int component, std::size_t count, int type) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = 0;
  a.componentType = component;
  a.count = count;
  a.type = type;
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size() - 1);
}

}  // namespace

void write_glb(const std::string& path, const chart::ChartSet& cs, const atlas::Atlas& atlas,
               const render::Image& texture, const GlbOptions& options) {
  if (atlas.charts.size() != cs.rectangles.size() ||
      cs.clustering.face_cluster.size() != cs.mesh.num_faces() ||
      cs.corner_uv.size() != cs.mesh.num_faces())
    throw UsageError(fmt::format("{}: the chart set and the atlas disagree in size", path));
  if (atlas.textures.size() > 1)
    throw UsageError(fmt::format("{}: the atlas has {} textures; the GLB holds one", path,
                                 atlas.textures.size()));
  if (texture.width != atlas.width || texture.height != atlas.height)
    throw UsageError(fmt::format("{}: the texture is {}x{}, the atlas {}x{}", path, texture.width,
                                 texture.height, atlas.width, atlas.height));
  if (cs.mesh.num_faces() == 0) throw UsageError(fmt::format("{}: the mesh has no faces", path));
  const std::vector<std::uint8_t> png = render::encode_png(texture);
  const SplitMesh m = split(cs, atlas);
  const std::size_t nv = m.positions.size() / 3;

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  model.buffers.emplace_back();
  constexpr int kArray = TINYGLTF_TARGET_ARRAY_BUFFER,
                kElements = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
  constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
  const int position = add_accessor(
      model, add_view(model, m.positions.data(), m.positions.size() * sizeof(float), kArray),
      kFloat, nv, TINYGLTF_TYPE_VEC3);
  // Validators compare min/max with the stored floats exactly: take them from the floats.
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -lo[0]);
  for (std::size_t i = 0; i < nv; ++i)
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<double>(m.positions[3 * i + a]));
      hi[a] = std::max(hi[a], static_cast<double>(m.positions[3 * i + a]));
    }
  model.accessors[static_cast<std::size_t>(position)].minValues = lo;
  model.accessors[static_cast<std::size_t>(position)].maxValues = hi;
  const int normal = add_accessor(
      model, add_view(model, m.normals.data(), m.normals.size() * sizeof(float), kArray), kFloat,
      nv, TINYGLTF_TYPE_VEC3);
  const int texcoord = add_accessor(
      model, add_view(model, m.texcoords.data(), m.texcoords.size() * sizeof(float), kArray),
      kFloat, nv, TINYGLTF_TYPE_VEC2);
  const int indices = add_accessor(
      model, add_view(model, m.indices.data(), m.indices.size() * sizeof(std::uint32_t), kElements),
      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, m.indices.size(), TINYGLTF_TYPE_SCALAR);

  tinygltf::Image image;
  image.name = "checker";
  image.mimeType = "image/png";
  image.bufferView = add_view(model, png.data(), png.size(), 0);
  model.images.push_back(image);
  tinygltf::Sampler sampler;
  // Bilinear without mipmaps: coarser levels would blend neighbouring charts across borders.
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
  model.samplers.push_back(sampler);
  tinygltf::Texture tex;
  tex.sampler = 0;
  tex.source = 0;
  model.textures.push_back(tex);
  tinygltf::Material material;
  material.name = "atlas";
  material.pbrMetallicRoughness.baseColorTexture.index = 0;
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 1.0;
  material.doubleSided = true;
  model.materials.push_back(material);

  tinygltf::Primitive primitive;
  primitive.attributes = {{"POSITION", position}, {"NORMAL", normal}, {"TEXCOORD_0", texcoord}};
  primitive.indices = indices;
  primitive.material = 0;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh gmesh;
  gmesh.name = "atlas";
  gmesh.primitives.push_back(primitive);
  model.meshes.push_back(gmesh);
  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, false, true))
    throw Error(fmt::format("{}: glTF encoding failed", path));
  const std::string bytes = stream.str();
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

}  // namespace rectatlas::io
