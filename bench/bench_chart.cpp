// Phase II and packing benchmark: SE before and after the stretch optimization, maximum stretch,
// PE, TE and seconds per stage on every shared mesh, beside the paper's Tables 1–2, then the
// scaling of Phase II on the built-in creature. Prints Markdown tables for BENCHMARKS.md.
//   build/release/bench/bench_chart [--resolution N] [--skip-scaling] [--threads N]

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/chart/chart.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/shapes.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

using namespace rectatlas;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void run(const char* name, const Mesh& mesh, const chart::ChartOptions& o, const char* paper) {
  const auto t0 = Clock::now();
  const cluster::Clustering c = cluster::cluster(mesh);
  const double t_cluster = since(t0);
  const chart::ChartSet cs = chart::parameterize(mesh, c, o);
  const auto t2 = Clock::now();
  const atlas::Atlas a = atlas::pack(cs.rectangles);
  const double t_pack = since(t2);
  const atlas::Metrics m = atlas::metrics(cs, a);
  const std::string problem = chart::check_chart_set(cs) + atlas::check_atlas(cs.rectangles, a);
  const auto& s = cs.stats;
  const double tris = static_cast<double>(mesh.num_faces());
  std::printf(
      "| %s | %zu | %zu (+%zu split) | %.3f | %.3f | %.3g | %.3g | %.3f | %.3f | %s | %.2f | %.2f "
      "(%.0fK/s) | %.3f | %lldx%lld |%s\n",
      name, mesh.num_faces(), cs.rectangles.size(), s.charts_split, s.stretch_embedded.efficiency,
      m.stretch_efficiency, s.stretch_embedded.max_linf, m.max_stretch, m.packing_efficiency,
      m.texture_efficiency, paper, t_cluster, s.seconds_total, tris / s.seconds_total / 1000.0,
      t_pack, static_cast<long long>(a.width), static_cast<long long>(a.height),
      problem.empty() ? "" : (" INVALID: " + problem).c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  chart::ChartOptions o;
  bool scaling = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--resolution") == 0 && i + 1 < argc)
      o.resolution = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
      o.threads = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--skip-scaling") == 0)
      scaling = false;
  }
  std::printf("Phase II at --resolution %d (SE/PE/TE of the paper's Table 1 in brackets)\n\n",
              o.resolution);
  std::printf(
      "| mesh | tris | charts | SE embedded | SE optimized | max stretch embedded | max stretch "
      "| PE | TE | paper SE / PE / TE | cluster s | Phase II s | pack s | atlas |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---|\n");
  const struct {
    const char* file;
    const char* paper;
  } meshes[] = {
      {"stanford-bunny.obj", "— (Phase II 823 tri/s)"},
      {"horse.obj", "0.750 / 0.817 / 0.613 (720 tri/s)"},
      {"gargoyle.obj", "0.727 / 0.836 / 0.609 (606 tri/s, 200K)"},
      {"dragon.obj", "0.648 / 0.829 / 0.537 (664 tri/s, 150K)"},
      {"feline.obj", "0.676 / 0.801 / 0.544 (1011 tri/s, 100K)"},
      {"demosthenes-low-res.obj", "—"},
      {"fandisk.obj", "—"},
      {"spot.obj", "—"},
  };
  for (const auto& m : meshes) {
    const std::string path = std::string(RECTATLAS_SHARED_MESHES) + "/" + m.file;
    run(m.file, io::read_mesh(path).mesh, o, m.paper);
  }
  if (!scaling) return 0;
  std::printf("\nScaling on the built-in creature\n\n");
  for (const std::size_t n : {10000, 50000, 200000, 1000000}) {
    const std::string name = "creature " + std::to_string(n / 1000) + "K";
    run(name.c_str(), shapes::make_shape(shapes::Shape::kCreature, n), o, "");
  }
  return 0;
}
