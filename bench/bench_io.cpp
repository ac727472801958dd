// Read + repair + half-edge build throughput, and mesh memory per triangle.
// Meshes: the largest shared mesh (horse.obj, 97K triangles) as OBJ and as binary PLY, and the
// built-in creature at 2M triangles as OBJ and binary PLY; tinyobjloader on the same OBJ files
// for comparison (it is not used by the library: see src/io/read_obj.cpp).
//   build/release/bench/bench_io [--benchmark_filter=...]

#include <rectatlas/io/read.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/shapes.h>

#include <benchmark/benchmark.h>
#include <tiny_obj_loader.h>

#include <filesystem>
#include <map>
#include <string>

#include <sys/resource.h>

namespace {

using namespace rectatlas;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rectatlas_bench_" + name)).string();
}

// Files made once per process: the shared horse and the 2M creature in both formats.
const std::string& input_file(const std::string& key) {
  static std::map<std::string, std::string> files;
  if (const auto it = files.find(key); it != files.end()) return it->second;
  const std::string horse = std::string(RECTATLAS_SHARED_MESHES) + "/horse.obj";
  std::string path;
  if (key == "horse.obj") {
    path = horse;
  } else if (key == "horse.ply") {
    path = temp_path("horse.ply");
    io::write_ply(path, io::read_mesh(horse).mesh);
  } else {
    const Mesh m = shapes::make_shape(shapes::Shape::kCreature, 2000000);
    path = temp_path(key);
    if (key == "creature2m.ply")
      io::write_ply(path, m);
    else
      io::write_obj(path, m);
  }
  return files[key] = path;
}

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

void BM_ReadRepairBuild(benchmark::State& state, const std::string& key) {
  const std::string& path = input_file(key);
  std::size_t faces = 0, bytes = 0;
  for (auto _ : state) {
    const mesh::RepairResult r = io::read_mesh(path);
    faces = r.mesh.num_faces();
    bytes = r.mesh.memory_bytes();
    benchmark::DoNotOptimize(r.mesh.num_edges());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * faces));
  state.counters["triangles"] = static_cast<double>(faces);
  state.counters["mesh_bytes_per_tri"] = static_cast<double>(bytes) / static_cast<double>(faces);
  state.counters["peak_rss_MB"] = static_cast<double>(peak_rss_kb()) / 1024.0;
}

void BM_ReadOnly(benchmark::State& state, const std::string& key) {
  const std::string& path = input_file(key);
  std::size_t faces = 0;
  for (auto _ : state) {
    const PolygonSoup soup = io::read_soup(path);
    faces = soup.num_faces();
    benchmark::DoNotOptimize(soup.face_vertices.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * faces));
}

void BM_TinyObjLoader(benchmark::State& state, const std::string& key) {
  const std::string& path = input_file(key);
  std::size_t faces = 0;
  for (auto _ : state) {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(), nullptr, true);
    faces = 0;
    for (const auto& s : shapes) faces += s.mesh.num_face_vertices.size();
    benchmark::DoNotOptimize(attrib.vertices.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * faces));
}

void BM_MakeCreature(benchmark::State& state) {
  for (auto _ : state) {
    const Mesh m =
        shapes::make_shape(shapes::Shape::kCreature, static_cast<std::size_t>(state.range(0)));
    benchmark::DoNotOptimize(m.num_faces());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK_CAPTURE(BM_ReadRepairBuild, horse_obj, std::string("horse.obj"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadRepairBuild, horse_ply_binary, std::string("horse.ply"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadRepairBuild, creature2m_obj, std::string("creature2m.obj"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadRepairBuild, creature2m_ply_binary, std::string("creature2m.ply"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadOnly, horse_obj, std::string("horse.obj"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadOnly, creature2m_ply_binary, std::string("creature2m.ply"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TinyObjLoader, horse_obj, std::string("horse.obj"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TinyObjLoader, creature2m_obj, std::string("creature2m.obj"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MakeCreature)->Arg(20000)->Arg(2000000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
