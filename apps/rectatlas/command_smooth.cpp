// `rectatlas smooth MESH|ATLAS_DIR -o DIR`: feature-preserving bilateral smoothing of the
// geometry image on the chart grids (paper §7, "Smoothing"), written as the smoothed geometry
// image, the input mesh with its vertices moved onto the smoothed surface, a preview and a report.

#include <rectatlas/atlas/atlas.h>
#include <rectatlas/io/read.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/polygon_mesh.h>
#include <rectatlas/mesh/soup.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/quad_mesh.h>
#include <rectatlas/pde/smoothing.h>
#include <rectatlas/render/render.h>
#include <rectatlas/writers/exr.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "atlas_image.h"
#include "atlas_report.h"
#include "commands.h"
#include "output_dir.h"
#include "pde_input.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

// Without --resolution or --texels-per-unit, a mesh is sampled at this many texels per mean
// edge: the noise of a scanned mesh lives at the scale of its edges, and the 5 × 5 window then
// spans about two edges (at the atlas default, 1024, the bunny has about 5 samples an edge,
// and its noise is wider than the window).
constexpr double kTexelsPerEdge = 2.0;

struct SmoothCommandOptions {
  PdeInputOptions input;
  std::string out_dir;
  pde::SmoothingOptions smoothing;
  bool overwrite = false;
};

// The input mesh with every vertex on the smoothed surface: the smoothed samples read
// bilinearly in the texel cell that holds the vertex. (Moving each vertex by the displacement
// read there instead would keep the input exactly where nothing moved, but also the part of the
// noise finer than a texel, which the bilinear cells of the noisy samples do not hold: on the
// bunny with noise of 0.2 edges its normal error stays at 10°, against 5° this way.)
Mesh moved_input(const PdeInput& in, const pde::ChartGrids& grids,
                 const pde::ChartField<Eigen::Vector3d>& smoothed) {
  const std::vector<Eigen::Vector3d> at =
      pde::read_at_vertices(grids, in.charts, smoothed, in.input_vertices);
  Mesh out = in.input_mesh;
  for (Vertex v : out.vertices())
    if (at[v.idx()].allFinite()) out.position(v) = at[v.idx()];
  return out;
}

// smoothed.obj: the input file's vertices and faces in its order (its polygons as they are),
// each vertex where its repaired copy went; a vertex on no face (repair drops it) or merged
// into another by --weld stays where it was. From an atlas folder: its mesh.obj's.
PolygonMesh in_file_order(const PdeInput& in, const Mesh& moved, const std::string& path) {
  PolygonMesh out;
  if (in.report.value("kind", "") != "mesh") {
    out.positions = moved.positions();
    for (Face f : moved.faces()) {
      const auto v = moved.vertices(f);
      const std::array<std::uint32_t, 3> corners = {static_cast<std::uint32_t>(v[0].idx()),
                                                    static_cast<std::uint32_t>(v[1].idx()),
                                                    static_cast<std::uint32_t>(v[2].idx())};
      out.add_face(corners);
    }
    return out;
  }
  const PolygonSoup soup = io::read_soup(path);
  out.positions = soup.positions;
  out.face_start = soup.face_start;
  out.face_vertices = soup.face_vertices;
  std::vector<std::uint8_t> placed(out.positions.size(), 0);
  for (std::size_t v = 0; v < in.file_vertex.size() && v < moved.num_vertices(); ++v) {
    const auto f = static_cast<std::size_t>(in.file_vertex[v]);
    if (f >= out.positions.size() || placed[f] != 0) continue;
    out.positions[f] = moved.positions()[v];
    placed[f] = 1;
  }
  return out;
}

render::Image before_after(const Mesh& before, const Mesh& after) {
  const render::Shader grey = [](Face, const Eigen::Vector3d&) {
    return Eigen::Vector3f(0.7F, 0.7F, 0.7F);
  };
  render::RenderOptions ro;
  ro.width = ro.height = 480;
  ro.smooth_shading = false;  // flat shading shows the noise
  const render::View view = render::default_views(1).front();
  const std::vector<render::Image> both = {render::render(before, grey, view, ro),
                                           render::render(after, grey, view, ro)};
  return render::hconcat(both);
}

int run_smooth(SmoothCommandOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  OutputDir out(opt.out_dir, opt.input.path, opt.overwrite);
  Progress progress(global.quiet);
  // load_pde_input() runs Phase I and II on the same usable threads.
  const int threads = usable_threads(opt.input.atlas.chart.threads);
  const PdeInput in = load_pde_input(opt.input, progress);
  const atlas::Atlas& single = in.atlas;
  require_atlas_image_fits(in, opt.input.path, "the geometry image takes");
  pde::SmoothingOptions so = opt.smoothing;
  so.progress = [&](int done, int total) {
    progress.fraction(static_cast<double>(done) / std::max(1, total));
    return true;
  };
  mesh::Stopwatch lap;
  pde::ChartGrids grids;
  pde::SmoothingResult r;
  std::vector<Eigen::Vector3d> image;
  Mesh smoothed;
  pde::QuadMeshResult quads;
  std::string quad_error;  // the quad mesh is not made at a cone of one quadrant
  double seconds_grids = 0.0;
  mesh::in_arena(threads, [&] {
    progress.stage("chart grids");
    pde::GridOptions go;
    go.halo = so.kernel_radius;
    go.boundary = pde::Boundary::kDirichlet;
    go.threads = threads;
    grids = pde::make_chart_grids(in.charts, single, go);
    seconds_grids = lap.lap();
    progress.stage("smoothing");
    r = pde::smooth_positions(grids, so);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    image = pde::to_atlas_image(grids, single, r.positions, Eigen::Vector3d(nan, nan, nan));
    smoothed = moved_input(in, grids, r.positions);
    try {
      quads = pde::quad_mesh(grids, r.positions);
    } catch (const MethodError& e) {
      quad_error = e.what();
    }
  });
  lap.lap();
  progress.stage("writing");
  const std::filesystem::path dir = out.path();
  std::array<std::vector<float>, 3> xyz;
  for (std::size_t c = 0; c < 3; ++c) {
    xyz[c].resize(image.size());
    for (std::size_t p = 0; p < image.size(); ++p) xyz[c][p] = static_cast<float>(image[p][c]);
  }
  io::write_exr((dir / "geometry_image.exr").string(),
                float_atlas_image<float>(single.width, single.height, {&xyz[0], &xyz[1], &xyz[2]}));
  io::write_obj((dir / "smoothed.obj").string(), in_file_order(in, smoothed, opt.input.path),
                "rectatlas smooth: the input's faces, its vertices on the smoothed surface");
  if (quad_error.empty())
    io::write_obj((dir / "quads.obj").string(), quads.mesh,
                  "rectatlas smooth: the smoothed quad mesh (paper §7), the paper's n-gons at "
                  "extraordinary samples");
  else if (!global.quiet)
    std::fprintf(stderr, "rectatlas: warning: %s: no quads.obj: %s\n", opt.input.path.c_str(),
                 quad_error.c_str());
  render::write_png((dir / "preview.png").string(), before_after(in.input_mesh, smoothed));
  const double seconds_writing = lap.lap();
  const std::size_t samples = grids.topology.num_samples();
  const auto spacings = [&](double d) { return r.spacing > 0.0 ? d / r.spacing : 0.0; };
  nlohmann::json per_iteration = nlohmann::json::array();
  for (const auto& it : r.per_iteration)
    per_iteration.push_back({{"mean_move", it.mean_move}, {"max_move", it.max_move}});
  nlohmann::json report = {
      {"format", "rectatlas-smooth"},
      {"version", 1},
      {"options",
       {{"iterations", r.iterations},
        {"sigma_spatial", r.sigma_spatial},
        {"sigma_range", r.sigma_range},
        {"sigma_normal", r.sigma_normal},
        {"normal_iterations", so.normal_iterations},
        {"kernel_radius", so.kernel_radius}}},
      {"iterations", r.iterations},
      {"stopped", r.stopped},
      {"samples", samples},
      {"mean_sample_spacing", r.spacing},
      {"extraordinary_vertices", grids.topology.extraordinary},
      {"quad_mesh", quad_error.empty() ? nlohmann::json{{"vertices", quads.mesh.num_vertices()},
                                                        {"faces", quads.mesh.num_faces()}}
                                       : nlohmann::json{{"error", quad_error}}},
      {"atlas", {{"width", single.width}, {"height", single.height}}},
      {"moved",
       {{"mean", r.mean_move},
        {"max", r.max_move},
        {"mean_spacings", spacings(r.mean_move)},
        {"max_spacings", spacings(r.max_move)}}},
      {"per_iteration", per_iteration},
      {"input", in.report}};
  report["seconds"] = {{"input", in.seconds},        {"grids", seconds_grids},
                       {"setup", r.seconds_setup},   {"iterations", r.seconds_iterations},
                       {"writing", seconds_writing}, {"total", start.seconds()}};
  report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  write_text_file((dir / "report.json").string(), report.dump(2) + "\n");
  out.finish();
  progress.done();
  std::printf(
      "smoothed %zu samples: %d iterations in %.2f s, moved %.3g mean, %.3g max (%.2f, %.2f "
      "sample spacings)\nwrote %s/smoothed.obj, quads.obj, geometry_image.exr, preview.png, "
      "report.json\n",
      samples, r.iterations, r.seconds_iterations, r.mean_move, r.max_move, spacings(r.mean_move),
      spacings(r.max_move), out.folder().string().c_str());
  return 0;
}

}  // namespace

std::function<int()> add_smooth_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<SmoothCommandOptions>();
  CLI::App* cmd =
      add_pde_command(app, "smooth",
                      "Feature-preserving bilateral smoothing of the geometry image (paper §7): "
                      "DIR/smoothed.obj, quads.obj, geometry_image.exr, preview.png, report.json",
                      opt->input, opt->out_dir);
  pde::SmoothingOptions& s = opt->smoothing;
  cmd->add_option("--iterations", s.iterations, "Iterations, 0 for the default (10)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--sigma-spatial", s.sigma_spatial,
                  "Spatial width in surface units, 0 for kernel radius / 2 mean sample spacings")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--sigma-range", s.sigma_range,
                  "Range width (offsets along the normal) in surface units, 0 for one mean "
                  "sample spacing")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--sigma-normal", s.sigma_normal,
                  "Width of the normal filter on |n - n_q|, 0 for 0.2 (about 11.5 degrees)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--normal-iterations", s.normal_iterations,
                  "Passes of the bilateral normal filter per iteration (0: Fleishman et al.)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  cmd->add_option("--kernel-radius", s.kernel_radius, "r: a (2r+1)^2 window, 1 ... 4")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global, cmd] {
    const bool density_given = cmd->get_option("--resolution")->count() > 0 ||
                               cmd->get_option("--texels-per-unit")->count() > 0;
    if (!density_given) opt->input.texels_per_mean_edge = kTexelsPerEdge;
    return run_smooth(*opt, global);
  };
}

}  // namespace rectatlas::cli
