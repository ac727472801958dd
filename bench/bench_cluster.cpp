// Phase I benchmark: clustering speed and shape on every shared mesh and the scaling curve on the
// built-in creature from 10K to 2M triangles. Prints Markdown tables for BENCHMARKS.md.
//   build/release/bench/bench_cluster [--skip-scaling] [--max-triangles N]

#include <rectatlas/cluster/cluster.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/shapes.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace rectatlas;

struct Row {
  std::size_t triangles = 0;
  std::size_t clusters = 0;
  int iterations = 0;
  double seconds = 0.0;
  double unassigned = 0.0;
  double median_rect = 0.0;
  double max_distortion = 0.0;
};

Row measure(const Mesh& mesh) {
  const auto start = std::chrono::steady_clock::now();
  const cluster::Clustering c = cluster::cluster(mesh);
  Row row;
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  row.triangles = mesh.num_faces();
  row.clusters = c.clusters.size();
  row.iterations = c.stats.iterations;
  row.unassigned = c.stats.unassigned_fraction_before_final;
  std::vector<double> rect;
  for (const auto& k : c.clusters) {
    rect.push_back(k.rectangularity);
    row.max_distortion = std::max(row.max_distortion, k.max_distortion);
  }
  std::sort(rect.begin(), rect.end());
  row.median_rect = rect.empty() ? 0.0 : rect[rect.size() / 2];
  if (const std::string problem = cluster::check_clustering(mesh, c); !problem.empty())
    std::fprintf(stderr, "INVALID clustering: %s\n", problem.c_str());
  return row;
}

void print(const char* name, const char* paper, const Row& r) {
  std::printf("| %s | %zu | %zu | %s | %d | %.2f | %.0f | %.2f%% | %.3f |\n", name, r.triangles,
              r.clusters, paper, r.iterations, r.seconds,
              static_cast<double>(r.triangles) / r.seconds, 100.0 * r.unassigned, r.median_rect);
}

}  // namespace

int main(int argc, char** argv) {
  bool scaling = true;
  std::size_t max_triangles = 2000000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--skip-scaling") == 0) scaling = false;
    if (std::strcmp(argv[i], "--max-triangles") == 0 && i + 1 < argc)
      max_triangles = std::strtoul(argv[++i], nullptr, 10);
  }
  struct Shared {
    const char* file;
    const char* paper;  // the paper's chart count (Table 2), where it reports the mesh
  };
  const Shared meshes[] = {{"stanford-bunny.obj", "64"},
                           {"horse.obj", "68"},
                           {"gargoyle.obj", "128 (200K tris)"},
                           {"dragon.obj", "164 (150K)"},
                           {"feline.obj", "120 (100K)"},
                           {"demosthenes-low-res.obj", "—"},
                           {"fandisk.obj", "—"},
                           {"spot.obj", "—"}};
  std::printf(
      "| mesh | triangles | charts | paper charts | iterations | seconds | triangles/s | "
      "unassigned before final | median rectangularity "
      "|\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Shared& s : meshes) {
    const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/" + s.file;
    print(s.file, s.paper, measure(io::read_mesh(path).mesh));
  }
  if (!scaling) return 0;
  std::printf(
      "\n| creature | triangles | charts | | iterations | seconds | triangles/s | unassigned "
      "before final | median rectangularity |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t n : {10000, 50000, 200000, 1000000, 2000000}) {
    if (n > max_triangles) break;
    const Mesh mesh = shapes::make_shape(shapes::Shape::kCreature, n);
    print("creature", "", measure(mesh));
  }
  return 0;
}
