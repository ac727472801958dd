// `rectatlas quad-mesh MESH|ATLAS_DIR -o DIR [--stride S] [--subdivide L] [--limit]
// [--triangulate-ngons]`: the quad mesh the atlas encodes (paper §7 "Quad Meshes", Fig. 9),
// written as DIR/quads.obj and quads.ply, preview.png (two views, its edges drawn), with
// --subdivide its Catmull–Clark refinement subdivided.obj (and subdivided.png), and report.json.

#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/parallel.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/mesh/surface_distance.h>
#include <rectatlas/mesh/topology.h>
#include <rectatlas/pde/catmull_clark.h>
#include <rectatlas/pde/chart_grids.h>
#include <rectatlas/pde/quad_mesh.h>
#include <rectatlas/render/render.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "commands.h"
#include "output_dir.h"
#include "pde_input.h"
#include "progress.h"
#include "threads.h"

namespace rectatlas::cli {
namespace {

struct QuadMeshCliOptions {
  PdeInputOptions input;
  std::string out_dir;
  bool overwrite = false;
  int stride = 1;
  int subdivide = 0;
  bool limit = false;
  bool triangulate_ngons = false;
};

// Larger meshes are not drawn (the preview of a subdivided mesh would need gigabytes).
constexpr std::size_t kMaxPreviewTriangles = 8'000'000;

nlohmann::json topology_json(const mesh::Topology& t, std::size_t v, std::size_t e, std::size_t f) {
  return {
      {"vertices", v},
      {"edges", e},
      {"faces", f},
      {"euler_characteristic", static_cast<long>(v) - static_cast<long>(e) + static_cast<long>(f)},
      {"genus", t.genus},
      {"boundary_loops", t.boundary_loops},
      {"components", t.components.size()}};
}

// The polygon mesh's topology as `rectatlas info` finds it, through its triangulation (which
// adds a centre to each face of more than 4 vertices: V − E + F of the polygons is the same).
nlohmann::json polygon_topology(const PolygonMesh& q, const Mesh& triangles) {
  const mesh::Topology t = mesh::topology(triangles);
  std::size_t edges = 0;
  for (std::size_t f = 0; f < q.num_faces(); ++f) edges += q.face_size(f);
  const std::size_t boundary = t.boundary_edges;
  return topology_json(t, q.num_vertices(), (edges + boundary) / 2, q.num_faces());
}

// Quad edges over the shaded surface: the texel grid lines of each face's chart every
// `every` texels (1 where the quads are large enough on screen), chart borders darker, the
// paper's n-gons orange.
render::Image quad_preview(const Mesh& triangles, const TriangulatedPolygons& tri,
                           const pde::QuadMeshResult& q, int every,
                           const std::vector<std::int64_t>& width,
                           const std::vector<std::int64_t>& height) {
  const PolygonMesh& m = q.mesh;
  const auto shader = [&](Face face, const Eigen::Vector3d& b) -> Eigen::Vector3f {
    const Index polygon = tri.face_of_triangle[face.idx()];
    const Index k = q.face_chart[polygon];
    if (k == kInvalidIndex) return {0.95f, 0.45f, 0.1f};
    // The texel of each triangle corner, by its vertex in the polygon.
    const auto corners = m.face(polygon);
    const auto v = triangles.vertices(face);
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    for (int c = 0; c < 3; ++c) {
      const auto at =
          std::find(corners.begin(), corners.end(), v[static_cast<std::size_t>(c)].idx());
      const auto& t =
          q.corner_texel[m.face_start[polygon] + static_cast<std::size_t>(at - corners.begin())];
      uv += b[c] * Eigen::Vector2d(t[0], t[1]);
    }
    const auto near_line = [&](double x, double spacing, double width_fraction) {
      const double r = x / spacing - std::round(x / spacing);
      return std::abs(r) < width_fraction;
    };
    const double border_width = 0.2 * every;
    if (uv.x() < border_width || uv.y() < border_width ||
        uv.x() > static_cast<double>(width[k]) - border_width ||
        uv.y() > static_cast<double>(height[k]) - border_width)
      return {0.02f, 0.02f, 0.08f};
    if (near_line(uv.x(), every, 0.09) || near_line(uv.y(), every, 0.09))
      return {0.12f, 0.14f, 0.25f};
    return {0.75f, 0.78f, 0.82f};
  };
  render::RenderOptions ro;
  ro.width = 720;
  ro.height = 720;
  ro.smooth_shading = false;
  const std::vector<render::View> views = render::default_views(2);
  const std::vector<render::Image> images = render::render_views(triangles, shader, views, ro);
  return render::hconcat(images);
}

double bounding_diagonal(const Mesh& m) {
  Eigen::AlignedBox3d box;
  for (const Vertex v : m.vertices()) box.extend(m.position(v));
  return box.diagonal().norm();
}

// Texels between drawn grid lines so that they lie about 6 pixels apart in a 720-pixel view.
int line_spacing(const PolygonMesh& m, std::size_t cells, int stride) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : m.positions) box.extend(p);
  double area = 0.0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const auto v = m.face(f);
    for (std::size_t c = 2; c < v.size(); ++c)
      area += 0.5 * (m.positions[v[c - 1]] - m.positions[v[0]])
                        .cross(m.positions[v[c]] - m.positions[v[0]])
                        .norm();
  }
  const double texel = std::sqrt(area / static_cast<double>(std::max<std::size_t>(cells, 1)));
  const double pixels_per_texel = 720.0 / (1.1 * box.diagonal().norm()) * texel;
  const int every = std::max(1, static_cast<int>(std::ceil(6.0 / pixels_per_texel)));
  return std::max(every, stride) / stride * stride;
}

int run_quad_mesh(QuadMeshCliOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  if (opt.limit && opt.subdivide == 0) throw UsageError("--limit: needs --subdivide L");
  OutputDir out(opt.out_dir, opt.input.path, opt.overwrite);
  Progress progress(global.quiet);
  const PdeInput in = load_pde_input(opt.input, progress);
  const int threads = usable_threads(opt.input.atlas.chart.threads);
  nlohmann::json seconds = {{"input", in.seconds}};
  pde::ChartGrids grids;
  pde::QuadMeshResult q;
  pde::CatmullClarkResult refined;
  mesh::in_arena(threads, [&] {
    progress.stage("chart grids");
    mesh::Stopwatch lap;
    pde::GridOptions go;
    go.threads = threads;
    grids = pde::make_chart_grids(in.charts, in.atlas, go);
    seconds["grids"] = lap.lap();
    progress.stage("quad mesh");
    pde::QuadMeshOptions qo;
    qo.stride = opt.stride;
    qo.split_ngons = opt.triangulate_ngons;
    q = pde::quad_mesh(grids, grids.positions, qo);
    seconds["quad_mesh"] = lap.lap();
    if (opt.subdivide > 0) {
      progress.stage("Catmull–Clark");
      pde::CatmullClarkOptions co;
      co.levels = opt.subdivide;
      co.limit = opt.limit;
      refined = pde::catmull_clark(q.mesh, co);
      seconds["catmull_clark"] = lap.lap();
    }
  });
  progress.stage("writing");
  mesh::Stopwatch lap;
  const std::filesystem::path dir = out.path();
  io::write_obj((dir / "quads.obj").string(), q.mesh, "rectatlas quad-mesh");
  io::write_ply((dir / "quads.ply").string(), q.mesh);
  TriangulatedPolygons tri = triangulate(q.mesh);
  const Mesh triangles = Mesh::from_triangles(tri.positions, tri.triangles);
  std::size_t cells = 0;
  for (const auto& r : grids.topology.rectangles)
    cells += static_cast<std::size_t>(r.width * r.height);
  const int every = line_spacing(q.mesh, cells, opt.stride);
  render::write_png(
      (dir / "preview.png").string(),
      quad_preview(triangles, tri, q, every, grids.layout->width, grids.layout->height));

  nlohmann::json report;
  report["input"] = in.report;
  report["input_topology"] = [&] {
    const mesh::Topology t = mesh::topology(in.input_mesh);
    return topology_json(t, in.input_mesh.num_vertices(), in.input_mesh.num_edges(),
                         in.input_mesh.num_faces());
  }();
  report["samples"] = grids.topology.num_samples();
  report["stride"] = opt.stride;
  report["triangulate_ngons"] = opt.triangulate_ngons;
  report["quad_mesh"] = polygon_topology(q.mesh, triangles);
  report["quad_mesh"]["quads"] = q.faces_by_size.count(4) ? q.faces_by_size.at(4) : 0;
  nlohmann::json by_size = nlohmann::json::object(), by_valence = nlohmann::json::object();
  for (const auto& [size, count] : q.faces_by_size) by_size[std::to_string(size)] = count;
  for (const auto& [valence, count] : q.ngons_by_valence)
    by_valence[std::to_string(valence)] = count;
  report["quad_mesh"]["faces_by_size"] = by_size;
  report["quad_mesh"]["ngons_by_valence"] = by_valence;
  report["quad_mesh"]["ngons_skipped"] = q.ngons_skipped;
  report["charts_not_strided"] = q.charts_not_strided;
  {
    progress.stage("distance to the input");
    const mesh::SurfaceDistanceResult d = mesh::surface_distance(triangles, in.input_mesh);
    const double diagonal = bounding_diagonal(in.input_mesh);
    report["distance_to_input"] = {
        {"hausdorff", d.hausdorff},
        {"mean", d.mean},
        {"hausdorff_of_diagonal", d.hausdorff / diagonal},
        {"mean_of_diagonal", d.mean / diagonal},
        {"quads_to_input", {{"mean", d.a_to_b.mean}, {"max", d.a_to_b.max}}},
        {"input_to_quads", {{"mean", d.b_to_a.mean}, {"max", d.b_to_a.max}}},
        {"samples", d.samples}};
  }
  report["preview_line_every_texels"] = every;
  if (opt.subdivide > 0) {
    io::write_obj((dir / "subdivided.obj").string(), refined.mesh,
                  "rectatlas quad-mesh --subdivide", refined.normals);
    TriangulatedPolygons rt = triangulate(refined.mesh);
    nlohmann::json sub = {{"levels", opt.subdivide}, {"limit", opt.limit}};
    if (rt.triangles.size() <= kMaxPreviewTriangles) {
      const Mesh rm = Mesh::from_triangles(std::move(rt.positions), rt.triangles);
      sub["topology"] = polygon_topology(refined.mesh, rm);
      const std::vector<render::View> views = render::default_views(2);
      const auto grey = [](Face, const Eigen::Vector3d&) -> Eigen::Vector3f {
        return {0.78f, 0.78f, 0.8f};
      };
      const std::vector<render::Image> images = render::render_views(rm, grey, views, {});
      render::write_png((dir / "subdivided.png").string(), render::hconcat(images));
    } else {
      sub["vertices"] = refined.mesh.num_vertices();
      sub["faces"] = refined.mesh.num_faces();
      sub["preview"] = fmt::format("not drawn: {} triangles", rt.triangles.size());
    }
    report["subdivided"] = sub;
  }
  seconds["write"] = lap.lap();
  seconds["total"] = start.seconds();
  report["seconds"] = seconds;
  write_text_file((dir / "report.json").string(), report.dump(2) + "\n");
  out.finish();
  progress.done();
  std::printf("quad mesh of %zu vertices and %zu faces (%zu n-gons) in %.2f s\nwrote %s\n",
              q.mesh.num_vertices(), q.mesh.num_faces(),
              q.mesh.num_faces() - (q.faces_by_size.count(4) ? q.faces_by_size.at(4) : 0),
              start.seconds(), out.folder().string().c_str());
  return 0;
}

}  // namespace

std::function<int()> add_quad_mesh_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<QuadMeshCliOptions>();
  CLI::App* cmd = add_pde_command(
      app, "quad-mesh",
      "The quad mesh the atlas encodes (paper §7): DIR/quads.obj, quads.ply, preview.png, "
      "report.json; with --subdivide, Catmull–Clark: subdivided.obj, subdivided.png",
      opt->input, opt->out_dir);
  cmd->add_option("--stride", opt->stride,
                  "Keep every S-th sample of each chart whose sizes are multiples of S")
      ->check(CLI::Range(1, 1024))
      ->default_str("1");
  cmd->add_option("--subdivide", opt->subdivide,
                  "Catmull–Clark levels (OpenSubdiv) applied to the quad mesh: subdivided.obj")
      ->check(CLI::Range(0, 6))
      ->default_str("0");
  cmd->add_flag("--limit", opt->limit,
                "With --subdivide: the refined vertices moved onto the limit surface, with its "
                "normals as vn lines");
  cmd->add_flag("--triangulate-ngons", opt->triangulate_ngons,
                "Split the n-gons around extraordinary vertices into the quads around their "
                "centre (an all-quad mesh, every sample a vertex)");
  add_overwrite_flag(*cmd, opt->overwrite);
  return [opt, &global] { return run_quad_mesh(*opt, global); };
}

}  // namespace rectatlas::cli
