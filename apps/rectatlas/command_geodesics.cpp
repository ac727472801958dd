// `rectatlas geodesics MESH|ATLAS_DIR -o DIR --source V[,V…] [--path-to V]`: geodesic distance by
// fast marching on the chart grids (paper §7), written as DIR/distance.ply (the input mesh in
// its file's vertex order with a float `distance` per vertex), distance.exr (the atlas image),
// isolines.png (the mesh rendered from two sides, the distance and its isolines per fragment),
// path.obj (the path to the --path-to vertex as a polyline) and report.json.

#include <rectatlas/atlas/pictures.h>
#include <rectatlas/io/atomic_file.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/geodesics.h>
#include <rectatlas/render/render.h>
#include <rectatlas/writers/exr.h>

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "atlas_image.h"
#include "commands.h"
#include "output_dir.h"
#include "pde_input.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

struct GeodesicsOptions {
  PdeInputOptions input;
  std::string out_dir;
  bool overwrite = false;
  std::vector<std::int64_t> sources;
  std::optional<std::int64_t> path_to;
  int exact_rings = pde::GeodesicOptions{}.exact_rings;
  double isoline_spacing = 0.0;  // 0: a twentieth of the largest distance
};

// The mesh vertex (of the input as repaired, i.e. of the chart set's mesh) of a file vertex.
Index mesh_vertex(const PdeInput& in, std::int64_t file_vertex, const char* option) {
  if (file_vertex < 0 || static_cast<std::size_t>(file_vertex) >= in.file_vertices)
    throw UsageError(fmt::format("{} {}: the input has vertices 0 … {}", option, file_vertex,
                                 in.file_vertices - 1));
  for (std::size_t v = 0; v < in.file_vertex.size(); ++v)
    if (in.file_vertex[v] == static_cast<Index>(file_vertex)) return static_cast<Index>(v);
  throw UsageError(
      fmt::format("{} {}: the vertex is on no face of the input", option, file_vertex));
}

// Per file vertex, the distance (the least of its copies where repair split it; NaN for a
// vertex on no face).
std::vector<float> file_distances(const PdeInput& in, const std::vector<double>& at_vertices) {
  std::vector<float> out(in.file_vertices, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t v = 0; v < in.file_vertex.size(); ++v) {
    float& d = out[in.file_vertex[v]];
    const auto x = static_cast<float>(at_vertices[v]);
    if (std::isnan(d) || x < d) d = x;
  }
  return out;
}

// Binary little-endian PLY: the file's vertices in its order (NaN position for one on no face),
// float x y z distance, and the input's faces.
void write_distance_ply(const std::string& path, const PdeInput& in,
                        const std::vector<float>& distance) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<std::array<float, 4>> vertices(in.file_vertices, {nan, nan, nan, nan});
  const Mesh& m = in.input_mesh;
  for (std::size_t v = 0; v < in.file_vertex.size(); ++v) {
    const Eigen::Vector3d& x = m.position(Vertex(static_cast<Index>(v)));
    vertices[in.file_vertex[v]] = {static_cast<float>(x.x()), static_cast<float>(x.y()),
                                   static_cast<float>(x.z()), 0.0F};
  }
  for (std::size_t v = 0; v < vertices.size(); ++v) vertices[v][3] = distance[v];
  io::AtomicFile file(path);
  file.write(
      fmt::format("ply\nformat binary_little_endian 1.0\ncomment rectatlas geodesics\n"
                  "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float distance\nelement face {}\n"
                  "property list uchar int vertex_indices\nend_header\n",
                  vertices.size(), m.num_faces()));
  static_assert(std::endian::native == std::endian::little, "PLY written in native order");
  file.write(vertices.data(), vertices.size() * sizeof(vertices[0]));
  std::vector<char> faces;
  faces.reserve(m.num_faces() * 13);
  for (Face f : m.faces()) {
    faces.push_back(3);
    for (Vertex v : m.vertices(f)) {
      const auto i = static_cast<std::int32_t>(in.file_vertex[v.idx()]);
      char bytes[4];
      std::memcpy(bytes, &i, 4);
      faces.insert(faces.end(), bytes, bytes + 4);
    }
  }
  file.write(faces.data(), faces.size());
  file.commit();
}

// The colour of the distance field at an atlas UV, per fragment: a blue-to-yellow ramp of the
// distance, bilinear in the atlas image (pixels off the charts left out), with a dark line
// where it is within 4% of the spacing of a multiple of it. The geodesic distance has unit
// gradient, so the lines are of one width on the surface.
Eigen::Vector3f isoline_colour(const std::vector<double>& image, const atlas::Atlas& a,
                               double max_distance, double spacing, const Eigen::Vector2d& uv) {
  const auto w = static_cast<std::int64_t>(a.width), h = static_cast<std::int64_t>(a.height);
  const double px = uv.x() * static_cast<double>(w) - 0.5,
               py = uv.y() * static_cast<double>(h) - 0.5;
  if (!std::isfinite(px) || !std::isfinite(py)) return {0.6f, 0.6f, 0.6f};
  const double fx0 = std::floor(px), fy0 = std::floor(py), fx = px - fx0, fy = py - fy0;
  double sum = 0.0, weight = 0.0;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      const auto x = std::clamp<std::int64_t>(static_cast<std::int64_t>(fx0) + dx, 0, w - 1);
      const auto y = std::clamp<std::int64_t>(static_cast<std::int64_t>(fy0) + dy, 0, h - 1);
      const double v = image[static_cast<std::size_t>(y * w + x)];
      const double c = (dx ? fx : 1.0 - fx) * (dy ? fy : 1.0 - fy);
      if (std::isfinite(v) && c > 0.0) {
        sum += c * v;
        weight += c;
      }
    }
  if (!(weight > 0.0)) return {0.6f, 0.6f, 0.6f};
  const double d = sum / weight;
  const double t = max_distance > 0.0 ? std::clamp(d / max_distance, 0.0, 1.0) : 0.0;
  const double off = std::abs(d / spacing - std::round(d / spacing));
  const bool line = off < 0.04;
  const std::array<double, 3> srgb =
      line ? std::array<double, 3>{0.05, 0.05, 0.1}
           : std::array<double, 3>{0.15 + 0.85 * t, 0.25 + 0.6 * t, 0.9 - 0.75 * t};
  Eigen::Vector3f out;
  for (int n = 0; n < 3; ++n)
    out[n] = render::srgb8_to_linear(static_cast<std::uint8_t>(std::lround(255.0 * srgb[n])));
  return out;
}

void write_path_obj(const std::string& path, const pde::GeodesicPath& p, std::int64_t from) {
  std::string text =
      fmt::format("# rectatlas geodesics: path from input vertex {}, length {:.9g}{}\n", from,
                  p.length, p.reached ? "" : " (it did not reach a source)");
  for (const Eigen::Vector3d& x : p.points)
    text += fmt::format("v {:.9g} {:.9g} {:.9g}\n", x.x(), x.y(), x.z());
  if (p.points.size() >= 2) {
    text += "l";
    for (std::size_t n = 1; n <= p.points.size(); ++n) text += fmt::format(" {}", n);
    text += "\n";
  }
  write_text_file(path, text);
}

int run_geodesics(GeodesicsOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  if (opt.sources.empty()) throw UsageError("--source: no vertex given");
  if (std::isnan(opt.isoline_spacing) || opt.isoline_spacing < 0.0)
    throw UsageError(fmt::format("--isoline-spacing {}: not ≥ 0", opt.isoline_spacing));
  OutputDir out(opt.out_dir, opt.input.path, opt.overwrite);
  Progress progress(global.quiet);
  const PdeInput in = load_pde_input(opt.input, progress);
  std::vector<pde::GeodesicSource> sources;
  for (std::int64_t s : opt.sources)
    sources.push_back(pde::GeodesicSource::at_vertex(mesh_vertex(in, s, "--source")));
  std::optional<Index> target;
  if (opt.path_to) target = mesh_vertex(in, *opt.path_to, "--path-to");
  const int threads = usable_threads(opt.input.atlas.chart.threads);
  nlohmann::json seconds = {{"input", in.seconds}};
  pde::GeodesicResult d;
  pde::GeodesicPath path;
  std::vector<double> at_vertices;
  pde::ChartGrids grids;
  mesh::in_arena(threads, [&] {
    progress.stage("chart grids");
    mesh::Stopwatch lap;
    pde::GridOptions go;
    go.threads = threads;
    grids = pde::make_chart_grids(in.charts, in.atlas, go);
    seconds["grids"] = lap.lap();
    progress.stage("fast marching");
    pde::GeodesicOptions o;
    o.exact_rings = opt.exact_rings;
    d = pde::geodesic_distance(grids, in.charts, sources, o);
    seconds["distance"] = lap.lap();
    if (target) {
      progress.stage("path");
      path = pde::geodesic_path(grids, in.charts, d, pde::GeodesicSource::at_vertex(*target));
      seconds["path"] = lap.lap();
    }
    at_vertices = pde::geodesic_at_vertices(grids, in.charts, d, in.input_vertices);
  });
  progress.stage("writing");
  mesh::Stopwatch lap;
  const std::filesystem::path dir = out.path();
  const std::vector<float> per_file_vertex = file_distances(in, at_vertices);
  write_distance_ply((dir / "distance.ply").string(), in, per_file_vertex);
  const std::vector<double> image =
      pde::to_atlas_image(grids, in.atlas, d.field, std::numeric_limits<double>::quiet_NaN());
  io::write_exr(
      (dir / "distance.exr").string(),
      float_atlas_image<double>(in.atlas.width, in.atlas.height, {&image, &image, &image}));
  const double spacing = opt.isoline_spacing > 0.0 ? opt.isoline_spacing : d.max_value / 20.0;
  render::write_png((dir / "isolines.png").string(),
                    atlas::atlas_field_picture(in.charts, in.atlas, [&](const Eigen::Vector2d& uv) {
                      return isoline_colour(image, in.atlas, d.max_value,
                                            spacing > 0.0 ? spacing : 1.0, uv);
                    }));
  if (target) write_path_obj((dir / "path.obj").string(), path, *opt.path_to);
  seconds["write"] = lap.lap();
  seconds["total"] = start.seconds();

  nlohmann::json report;
  report["input"] = in.report;
  report["sources"] = opt.sources;
  report["samples"] = d.distance.size();
  report["reached"] = d.reached;
  report["max_distance"] = d.max_value;
  report["isoline_spacing"] = spacing;
  report["exact_rings"] = opt.exact_rings;
  if (target)
    report["path"] = {{"to", *opt.path_to},
                      {"length", path.length},
                      {"points", path.points.size()},
                      {"reached_source", path.reached},
                      {"distance_there", at_vertices[*target]}};
  report["seconds"] = seconds;
  write_text_file((dir / "report.json").string(), report.dump(2) + "\n");
  out.finish();
  progress.done();
  std::printf(
      "geodesic distance from %zu source%s over %zu samples (largest %.6g) in %.2f s%s\n"
      "wrote %s\n",
      sources.size(), sources.size() == 1 ? "" : "s", d.distance.size(), d.max_value,
      start.seconds(),
      target ? fmt::format("; path to {} of length {:.6g}", *opt.path_to, path.length).c_str() : "",
      out.folder().string().c_str());
  return 0;
}

}  // namespace

std::function<int()> add_geodesics_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<GeodesicsOptions>();
  CLI::App* cmd = add_pde_command(
      app, "geodesics",
      "Geodesic distance by fast marching on the chart grids (paper §7): DIR/distance.ply, "
      "distance.exr, isolines.png, path.obj, report.json",
      opt->input, opt->out_dir);
  cmd->add_option("--source", opt->sources,
                  "Source vertices, 0-based indices in the input file's order (V[,V...])")
      ->required()
      ->delimiter(',');
  cmd->add_option("--path-to", opt->path_to,
                  "Also trace the geodesic path from this vertex (file order) to the nearest "
                  "source: DIR/path.obj");
  cmd->add_option("--exact-rings", opt->exact_rings,
                  "Texel rings around each source started from their straight-line distance")
      ->check(CLI::Range(0, 16))
      ->default_str(std::to_string(opt->exact_rings));
  cmd->add_option("--isoline-spacing", opt->isoline_spacing,
                  "Distance between isolines in isolines.png; 0: a twentieth of the largest")
      ->default_str("0");
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_geodesics(*opt, global); };
}

}  // namespace rectatlas::cli
