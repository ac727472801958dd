// Prints the Markdown table of the paper's Tables 1–2 (Carr et al. 2006) for outputs of
// `rectatlas atlas`, beside the paper's figures. bench/paper_tables.sh runs the meshes and calls
//   paper_tables MESH_FILE OUT_DIR WALL_SECONDS [MESH_FILE OUT_DIR WALL_SECONDS ...]

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

// Tables 1 and 2 of the paper, by shared mesh file name.
struct Paper {
  const char* file;
  const char* tris;
  const char* charts;
  const char* se_pe_te;
  const char* cluster;  // seconds (triangles/s)
  const char* param;    // seconds (triangles/s)
  const char* packing;  // seconds (charts/s)
};

constexpr Paper kPaper[] = {
    {"stanford-bunny.obj", "69K", "64", "—", "91 (766/s)", "84 (823/s)", "3.69 (17/s)"},
    {"horse.obj", "97K", "68", "0.750 / 0.817 / 0.613", "82 (1190/s)", "135 (720/s)",
     "4.23 (16/s)"},
    {"gargoyle.obj", "200K", "128", "0.727 / 0.836 / 0.609", "395 (506/s)", "330 (606/s)",
     "5.76 (22/s)"},
    {"feline.obj", "100K", "120", "0.676 / 0.801 / 0.544", "238 (420/s)", "99 (1011/s)",
     "4.78 (25/s)"},
    {"dragon.obj", "150K", "164", "0.648 / 0.829 / 0.537", "390 (385/s)", "226 (664/s)",
     "7.98 (21/s)"},
};

const Paper* paper_row(const std::string& file) {
  for (const Paper& p : kPaper)
    if (file == p.file) return &p;
  return nullptr;
}

std::string rate(double count, double seconds, const char* unit) {
  char buf[64];
  const double r = seconds > 0.0 ? count / seconds : 0.0;
  if (r >= 10000.0)
    std::snprintf(buf, sizeof buf, "%.2f (%.0fK %s/s)", seconds, r / 1000.0, unit);
  else
    std::snprintf(buf, sizeof buf, "%.3f (%.0f %s/s)", seconds, r, unit);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || (argc - 1) % 3 != 0) {
    std::fprintf(stderr, "usage: paper_tables MESH_FILE OUT_DIR WALL_SECONDS ...\n");
    return 2;
  }
  std::printf(
      "| mesh | tris | charts | SE / PE / TE | max stretch | atlas | cluster s | parameterize s | "
      "pack s | end to end (wall) | peak memory |\n"
      "|---|---:|---:|---|---:|---|---:|---:|---:|---:|---:|\n");
  for (int i = 1; i + 2 < argc; i += 3) {
    const std::string file = std::filesystem::path(argv[i]).filename().string();
    const std::filesystem::path dir = argv[i + 1];
    const double wall = std::atof(argv[i + 2]);
    std::ifstream in(dir / "atlas.json");
    if (!in) {
      std::printf("| %s | failed: no atlas.json in %s |\n", file.c_str(), dir.string().c_str());
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto& m = j["metrics"];
    const auto& s = j["seconds"];
    const double tris = j["input"]["faces"].get<double>();
    const double charts = static_cast<double>(j["charts"].size());
    char quality[96];
    std::snprintf(quality, sizeof quality, "**%.3f / %.3f / %.3f**",
                  m["stretch_efficiency"].get<double>(), m["packing_efficiency"].get<double>(),
                  m["texture_efficiency"].get<double>());
    const double mb = j.contains("memory") ? j["memory"]["peak_rss_mb"].get<double>() : 0.0;
    std::printf("| %s | %.0fK | %.0f | %s | %.3g | %lldx%lld | %s | %s | %s | %s | %.0f MB |\n",
                file.c_str(), tris / 1000.0, charts, quality, m["max_stretch"].get<double>(),
                j["width"].get<long long>(), j["height"].get<long long>(),
                rate(tris, s["cluster"].get<double>(), "tri").c_str(),
                rate(tris, s["parameterize"].get<double>(), "tri").c_str(),
                rate(charts, s["pack"].get<double>(), "chart").c_str(),
                rate(tris, wall, "tri").c_str(), mb);
    if (const Paper* p = paper_row(file))
      std::printf("| *paper* | %s | %s | %s | | | %s | %s | %s | | |\n", p->tris, p->charts,
                  p->se_pe_te, p->cluster, p->param, p->packing);
  }
  return 0;
}
