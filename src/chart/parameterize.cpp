#include <rectatlas/chart.h>
#include <rectatlas/error.h>
#include <rectatlas/geometry.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "chart/cut_surface.h"

namespace rectatlas::chart {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void validate(const ChartOptions& o) {
  if (!(o.texels_per_unit >= 0.0) || !std::isfinite(o.texels_per_unit))
    throw UsageError("parameterize: texels_per_unit must be >= 0 and finite");
  if (o.texels_per_unit == 0.0 && (o.resolution < 2 || o.resolution > 1 << 16))
    throw UsageError("parameterize: resolution must be in 2 .. 65536");
  if (!(o.packing_fill > 0.0 && o.packing_fill <= 1.0))
    throw UsageError("parameterize: packing_fill must be in (0, 1]");
  if (!(o.gamma_growth > 1.0) || o.max_gamma_attempts < 1)
    throw UsageError("parameterize: gamma_growth must be > 1 and max_gamma_attempts >= 1");
  if (o.threads < 0) throw UsageError("parameterize: threads must be >= 0");
}

// One attempt at γ: a fresh copy refined by the corner placement.
struct Attempt {
  Mesh mesh;
  cluster::Clustering clustering;
  Borders borders;
  CornerResult corners;
  // Per face, its input face: faces made by splits copy their parent's value.
  FaceAttribute<Index> source;
};

Attempt place(const Mesh& mesh, const cluster::Clustering& clustering, double gamma) {
  Attempt a{mesh, clustering, {}, {}, {}};
  a.source = a.mesh.add_face_attribute<Index>(kInvalidIndex);
  for (Face f : a.mesh.faces()) a.source[f] = f.idx();
  a.borders = find_borders(a.mesh, a.clustering);
  assign_texel_lengths(a.borders, gamma);
  a.corners = place_corners(a.mesh, a.clustering, a.borders);
  return a;
}

double sample_area(const CornerResult& c) {
  double s = 0.0;
  for (const ChartRectangle& r : c.charts)
    s += static_cast<double>(r.width + 1) * static_cast<double>(r.height + 1);
  return s;
}

// γ for about resolution² × fill texels of sample blocks: the blocks' area grows as γ², so a
// few rescalings from the area-based guess converge.
double gamma_for_resolution(const Mesh& mesh, const cluster::Clustering& clustering,
                            const ChartOptions& o) {
  const double area = mesh::total_area(mesh);
  if (!(area > 0.0)) throw MethodError("parameterize: the mesh has zero surface area");
  const double target = static_cast<double>(o.resolution) * o.resolution * o.packing_fill;
  double gamma = std::sqrt(target / area);
  for (int i = 0; i < 3; ++i) {
    const Attempt a = place(mesh, clustering, gamma);
    if (!a.corners.ok) break;  // the attempts in parameterize() raise γ as needed
    gamma *= std::sqrt(target / sample_area(a.corners));
  }
  return gamma;
}

}  // namespace

ChartSet parameterize(const Mesh& mesh, const cluster::Clustering& clustering,
                      const ChartOptions& options) {
  const auto start = Clock::now();
  validate(options);
  if (clustering.face_cluster.size() != mesh.num_faces())
    throw UsageError("parameterize: the clustering is not of this mesh");
  const auto progress = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  ChartSet out;
  progress("placing corners");
  double gamma = options.texels_per_unit > 0.0 ? options.texels_per_unit
                                               : gamma_for_resolution(mesh, clustering, options);
  Attempt a;
  for (int attempt = 1;; ++attempt) {
    a = place(mesh, clustering, gamma);
    out.stats.gamma_attempts = attempt;
    if (a.corners.ok) break;
    if (attempt >= options.max_gamma_attempts)
      throw MethodError(fmt::format(
          "chart {}: cannot be mapped to a rectangle ({}) even at {:.6g} texels per unit",
          a.corners.failed_chart, a.corners.reason, gamma));
    gamma *= options.gamma_growth;
  }
  out.stats.seconds_borders = since(start);

  progress("embedding charts");
  const auto t_embed = Clock::now();
  RectangleEmbeddingOptions eo = options.embedding;
  if (eo.threads == 0) eo.threads = options.threads;
  RectangleEmbedding e = embed_charts(a.mesh, a.clustering, a.borders, a.corners, eo);
  out.stats.crossing_edges_split = e.crossing_edges_split;
  out.stats.vertices_inserted = a.mesh.num_vertices() - mesh.num_vertices();
  out.stats.seconds_embedding = since(t_embed);

  out.source_face.reserve(a.mesh.num_faces());
  for (Face f : a.mesh.faces()) out.source_face.push_back(Face(a.source[f]));
  out.mesh = std::move(a.mesh);
  out.clustering = std::move(a.clustering);
  out.borders = std::move(a.borders);
  out.rectangles = std::move(a.corners.charts);
  out.corner_uv = std::move(e.corner_uv);
  out.gamma = gamma;
  out.stats.stretch_embedded = chart_stretch(out);

  progress("optimizing stretch");
  const auto t_opt = Clock::now();
  StretchOptimizationOptions so = options.optimization;
  if (so.threads == 0) so.threads = options.threads;
  optimize_stretch(out.mesh, out.clustering, out.borders, out.rectangles, out.corner_uv, so);
  out.stats.stretch_optimized = chart_stretch(out);
  out.stats.seconds_optimization = since(t_opt);

  out.stats.seconds_total = since(start);
  return out;
}

StretchSummary chart_stretch(const ChartSet& c) {
  std::vector<std::array<Eigen::Vector3d, 3>> p(c.mesh.num_faces());
  for (Face f : c.mesh.faces()) {
    const auto vs = c.mesh.vertices(f);
    for (int j = 0; j < 3; ++j) p[f.idx()][j] = c.mesh.position(vs[j]);
  }
  return stretch_summary(p, c.corner_uv);
}

}  // namespace rectatlas::chart
