#include <rectatlas/chart/chart.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/stopwatch.h>

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <cmath>

#include <rectatlas/mesh/parallel.h>
#include "chart/embedding_cache.h"
#include "chart/fair_borders.h"
#include "chart/order_by_chart.h"
#include "chart/split_chart.h"

namespace rectatlas::chart {
namespace {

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
  if (o.max_split_rounds < 0 || !(o.collapse_ratio >= 0.0 && o.collapse_ratio < 1.0))
    throw UsageError("parameterize: max_split_rounds must be >= 0 and collapse_ratio in [0, 1)");
  if (!(o.fair_min_turn_degrees >= 0.0 && o.fair_min_turn_degrees < 180.0))
    throw UsageError("parameterize: fair_min_turn_degrees must be in [0, 180)");
  if (!(o.split_below_se >= 0.0 && o.split_below_se <= 1.0))
    throw UsageError("parameterize: split_below_se must be in [0, 1]");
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

// The texel-density balance of the last split round, carried over so that the texel lengths of
// charts away from the splits stay as they were and their solves can be reused.
struct Balance {
  std::vector<double> factor;         // per chart; empty: none yet
  std::vector<std::uint8_t> settled;  // per chart: 1 keeps its factor
};

// §5.2's texel lengths; with balancing, scaled per chart so its rectangle w × h ≈ γ² × area.
void assign_lengths(Borders& borders, const Mesh& mesh, const cluster::Clustering& clustering,
                    double gamma, const ChartOptions& o, Balance* balance = nullptr) {
  if (!o.balance_texel_density) {
    assign_texel_lengths(borders, gamma);
    return;
  }
  std::vector<double> target(clustering.clusters.size(), 0.0);
  for (std::size_t k = 0; k < target.size(); ++k) {
    double area = 0.0;
    for (Face f : clustering.clusters[k].faces) area += mesh::face_area(mesh, f);
    const Eigen::Vector2d& e = clustering.clusters[k].extent;
    const double aspect = e.x() > 0.0 && e.y() > 0.0 ? e.y() / e.x() : 1.0;
    // w = p / (2 + 2α) and h = α w give w h = γ² A for this perimeter.
    target[k] = (2.0 + 2.0 * aspect) * gamma * std::sqrt(area / aspect);
  }
  assign_balanced_texel_lengths(borders, gamma, target, o.max_density_factor,
                                balance ? &balance->factor : nullptr,
                                balance ? &balance->settled : nullptr);
}

Attempt place(const Mesh& mesh, const cluster::Clustering& clustering, double gamma,
              const ChartOptions& o, Balance& balance) {
  Attempt a{mesh, clustering, {}, {}, {}};
  a.source = a.mesh.add_face_attribute<Index>(kInvalidIndex);
  for (Face f : a.mesh.faces()) a.source[f] = f.idx();
  a.borders = find_borders(a.mesh, a.clustering);
  assign_lengths(a.borders, a.mesh, a.clustering, gamma, o, &balance);
  a.corners = place_corners(a.mesh, a.clustering, a.borders, o.corners);
  return a;
}

// The rectangles §5.2 gives the charts at γ, estimated from their texel perimeters p and Phase I
// aspects α (w = p / (2 + 2α), h = p/2 − w, each at least a texel): their sample blocks
// (w+1)(h+1) in all, and the longest side.
struct BlockEstimate {
  double blocks = 0.0;
  double longest_side = 0.0;
};

BlockEstimate estimate_blocks(Borders& borders, const Mesh& mesh,
                              const cluster::Clustering& clustering, double gamma,
                              const ChartOptions& o) {
  assign_lengths(borders, mesh, clustering, gamma, o);
  const std::vector<std::int64_t> p = loop_perimeters(borders);
  BlockEstimate e;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Eigen::Vector2d& x = clustering.clusters[k].extent;
    const double aspect = x.x() > 0.0 && x.y() > 0.0 ? x.y() / x.x() : 1.0;
    const double w = std::max(1.0, static_cast<double>(p[k]) / (2.0 + 2.0 * aspect));
    const double h = std::max(1.0, static_cast<double>(p[k]) / 2.0 - w);
    e.blocks += (w + 1.0) * (h + 1.0);
    e.longest_side = std::max({e.longest_side, w, h});
  }
  return e;
}

// γ for about resolution² × fill texels of sample blocks, estimated from the borders alone;
// their area grows as γ², and a few rescalings from the area-based guess absorb the rounding of
// segment lengths. Two limits keep the atlas near resolution²: below twice the texels the charts
// need at the least (every segment a texel), the target is raised to that, and no chart may be
// longer than `resolution` texels (a needle would otherwise get an atlas of a million texels by
// one, its width at the one-texel minimum).
GammaChoice gamma_for_resolution(const Mesh& mesh, const cluster::Clustering& clustering,
                                 const ChartOptions& o) {
  const double area = mesh::total_area(mesh);
  if (!(area > 0.0)) throw MethodError("the mesh has zero surface area");
  GammaChoice c;
  c.requested_texels = static_cast<double>(o.resolution) * o.resolution * o.packing_fill;
  double gamma = std::sqrt(c.requested_texels / area);
  Borders borders = find_borders(mesh, clustering);
  c.minimum_texels = estimate_blocks(borders, mesh, clustering, gamma * 1e-9, o).blocks;
  const double target = std::max(c.requested_texels, 2.0 * c.minimum_texels);
  c.resolution_raised = target > c.requested_texels;
  for (int i = 0; i < 4; ++i) {
    const BlockEstimate e = estimate_blocks(borders, mesh, clustering, gamma, o);
    gamma *= std::sqrt(target / e.blocks);
  }
  for (int i = 0; i < 4; ++i) {
    const BlockEstimate e = estimate_blocks(borders, mesh, clustering, gamma, o);
    if (e.longest_side <= o.resolution) break;
    c.length_capped = true;
    gamma *= static_cast<double>(o.resolution) / e.longest_side;
  }
  c.gamma = gamma;
  return c;
}

std::vector<Index> widened_charts(const ChartSet& cs) {
  std::vector<double> area(cs.rectangles.size(), 0.0);
  for (Face f : cs.mesh.faces())
    area[cs.clustering.face_cluster[f.idx()]] += mesh::face_area(cs.mesh, f);
  std::vector<Index> widened;
  for (std::size_t k = 0; k < cs.rectangles.size(); ++k) {
    const ChartRectangle& r = cs.rectangles[k];
    const auto longer = static_cast<double>(std::max(r.width, r.height));
    if (std::min(r.width, r.height) <= 1 &&
        area[k] * cs.gamma * cs.gamma / longer < kWidenedBelowTexels)
      widened.push_back(static_cast<Index>(k));
  }
  return widened;
}

// Phase II's steps (§5.1–§5.4) on one clustering, in the order parameterize() runs them; the
// rounds that split collapsed charts share the embedding cache, the texel-density balance and
// the task arena.
class Parameterizer {
 public:
  Parameterizer(const Mesh& input, const cluster::Clustering& clustering,
                const ChartOptions& options)
      : input_(input),
        options_(options),
        ordered_(detail::order_by_chart(input, clustering)),
        arena_(mesh::arena_threads(options.threads)) {
    embedding_ = options.embedding;
    if (embedding_.threads == 0) embedding_.threads = options.threads;
  }

  //! The charts of the input's clustering, each mapped to its rectangle, before §5.4.
  ChartSet charts();

 private:
  void progress(const std::string& s) const {
    if (options_.progress) options_.progress(s);
  }
  // The input with its faces in chart order, its borders faired; `ordered_.source` maps its
  // faces back to the input's.
  void fair_borders(ChartStats& stats);
  // The corners of every chart at γ, raising γ until every chart has them (§5.2).
  Attempt place_at_rising_gamma(double& gamma, ChartStats& stats);
  RectangleEmbedding embed(Attempt& a, ChartStats& stats);
  // Per chart, the input face to split it at: where its embedding collapsed, or its worst face
  // when its own SE is too low; invalid for a chart that stays. Leaves the whole mesh's stretch
  // sums in embedded_.
  std::vector<Face> collapsed_charts(const Attempt& a, const RectangleEmbedding& e, double gamma);
  // Splits the collapsed charts of round `round`; whether any was split.
  bool split_collapsed(const std::vector<Face>& collapsed, int round);

  const Mesh& input_;
  const ChartOptions& options_;
  detail::ChartOrderedMesh ordered_;
  RectangleEmbeddingOptions embedding_;
  detail::EmbeddingCache cache_;
  Balance balance_;
  param::StretchSums embedded_;  // the whole mesh's, of the last round
  tbb::task_arena arena_;
};

void Parameterizer::fair_borders(ChartStats& stats) {
  if (!options_.fair_borders) return;
  progress("fairing borders");
  detail::FairBordersResult fair = detail::fair_borders(
      ordered_.mesh, ordered_.clustering, {.min_turn_degrees = options_.fair_min_turn_degrees});
  stats.vertices_faired = fair.vertices_cut;
  for (Face& f : fair.source) f = ordered_.source[f.idx()];
  ordered_.source = std::move(fair.source);
}

Attempt Parameterizer::place_at_rising_gamma(double& gamma, ChartStats& stats) {
  for (int attempt = 1;; ++attempt) {
    // Every attempt starts from the last round's balance.
    Balance tried = balance_;
    Attempt a = place(ordered_.mesh, ordered_.clustering, gamma, options_, tried);
    if (a.corners.ok) balance_ = std::move(tried);
    stats.gamma_attempts = attempt;
    if (a.corners.ok) return a;
    if (attempt >= options_.max_gamma_attempts)
      throw MethodError(fmt::format(
          "chart {}: cannot be mapped to a rectangle ({}) even at {:.6g} texels per unit",
          a.corners.failed_chart, a.corners.reason, gamma));
    progress(fmt::format("chart {} at {:.4g} texels per unit: {}; raising it",
                         a.corners.failed_chart, gamma, a.corners.reason));
    gamma *= options_.gamma_growth;
  }
}

RectangleEmbedding Parameterizer::embed(Attempt& a, ChartStats& stats) {
  progress("embedding charts");
  const mesh::Stopwatch t_embed;
  RectangleEmbedding e =
      detail::embed_charts_cached(a.mesh, a.clustering, a.borders, a.corners, embedding_,
                                  options_.reuse_embeddings ? &cache_ : nullptr);
  stats.crossing_edges_split = e.crossing_edges_split;
  stats.vertices_inserted = a.mesh.num_vertices() - input_.num_vertices();
  stats.seconds_embedding += t_embed.seconds();
  return e;
}

std::vector<Face> Parameterizer::collapsed_charts(const Attempt& a, const RectangleEmbedding& e,
                                                  double gamma) {
  const std::size_t n = a.clustering.clusters.size();
  std::vector<Face> collapsed(n), worst(n);
  std::vector<double> worst_l2(n, 0.0);
  std::vector<param::StretchSums> sums(n);
  embedded_ = {};
  std::vector<param::FaceStretch> stretch(a.mesh.num_faces());
  arena_.execute([&] {
    mesh::parallel_for(static_cast<Index>(stretch.size()), 4096, [&](Index i) {
      const auto vs = a.mesh.vertices(Face(i));
      stretch[i] = param::face_stretch(
          {a.mesh.position(vs[0]), a.mesh.position(vs[1]), a.mesh.position(vs[2])}, e.corner_uv[i]);
    });
  });
  // Summed in face order, so the sums do not depend on the threads.
  for (Face f : a.mesh.faces()) {
    const Index k = a.clustering.face_cluster[f.idx()];
    const param::FaceStretch& fs = stretch[f.idx()];
    sums[k].add(fs);
    embedded_.add(fs);
    if (fs.l2 > worst_l2[k]) {
      worst_l2[k] = fs.l2;
      worst[k] = Face(a.source[f]);
    }
    // Collapsed: the UV area, or the UV width in some direction (the largest singular value
    // Γ of the texel → surface map against 1/γ), shrunk by 1/collapse_ratio or more.
    if (!collapsed[k].is_valid() &&
        (fs.uv_area < options_.collapse_ratio * gamma * gamma * fs.surface_area ||
         fs.linf * gamma > 1.0 / options_.collapse_ratio))
      collapsed[k] = Face(a.source[f]);
  }
  // The chart's own SE: its stretch at its own texel density, 1 for an isometry.
  for (Index k = 0; k < n; ++k)
    if (!collapsed[k].is_valid() &&
        a.clustering.clusters[k].faces.size() >= options_.split_min_faces &&
        sums[k].summary().efficiency < options_.split_below_se)
      collapsed[k] = worst[k];
  return collapsed;
}

bool Parameterizer::split_collapsed(const std::vector<Face>& collapsed, int round) {
  cluster::Clustering& charts = ordered_.clustering;
  bool split = false;
  // Only the two parts of a split chart balance their texel density again (from the
  // parent's factor); every other chart keeps its own.
  balance_.settled.assign(collapsed.size(), 1);
  if (round < options_.max_split_rounds)
    for (Index k = 0; k < collapsed.size(); ++k)
      if (collapsed[k].is_valid() && charts.face_cluster[collapsed[k].idx()] == k) {
        const bool done = detail::split_chart(ordered_.mesh, charts, k, collapsed[k]);
        if (done) {
          balance_.settled[k] = 0;
          balance_.settled.push_back(0);
          if (!balance_.factor.empty()) balance_.factor.push_back(balance_.factor[k]);
        }
        progress(fmt::format("chart {} collapses at face {}: {}", k, collapsed[k].idx(),
                             done ? "split in two" : "cannot be split into two disks"));
        split = done || split;
      }
  return split;
}

ChartSet Parameterizer::charts() {
  ChartSet out;
  fair_borders(out.stats);
  progress("placing corners");
  GammaChoice choice;
  if (options_.texels_per_unit > 0.0)
    choice.gamma = options_.texels_per_unit;
  else
    choice = gamma_for_resolution(ordered_.mesh, ordered_.clustering, options_);
  out.stats.gamma_choice = choice;
  // A chart whose embedding collapsed somewhere is split in two and everything is redone
  // (split_chart.h says why); the split works on the input faces the collapsed ones came from.
  for (int round = 0;; ++round) {
    const mesh::Stopwatch t_borders;
    double gamma = choice.gamma;
    Attempt a = place_at_rising_gamma(gamma, out.stats);
    out.stats.seconds_borders += t_borders.seconds();
    RectangleEmbedding e = embed(a, out.stats);
    if (split_collapsed(collapsed_charts(a, e, gamma), round)) {
      ++out.stats.split_rounds;
      continue;
    }
    out.source_face.reserve(a.mesh.num_faces());
    for (Face f : a.mesh.faces()) out.source_face.push_back(ordered_.source[a.source[f]]);
    out.mesh = std::move(a.mesh);
    out.clustering = std::move(a.clustering);
    out.borders = std::move(a.borders);
    out.rectangles = std::move(a.corners.charts);
    out.corner_uv = std::move(e.corner_uv);
    out.gamma = gamma;
    break;
  }
  out.stats.embeddings_reused = cache_.hits;
  out.stats.stretch_embedded = embedded_.summary();
  return out;
}

}  // namespace

ChartSet parameterize(const Mesh& input, const cluster::Clustering& clustering,
                      const ChartOptions& options) {
  const mesh::Stopwatch start;
  validate(options);
  if (clustering.face_cluster.size() != input.num_faces())
    throw UsageError("parameterize: the clustering is not of this mesh");
  ChartSet out = Parameterizer(input, clustering, options).charts();
  out.stats.charts_split = out.rectangles.size() - clustering.clusters.size();
  out.stats.charts_widened = widened_charts(out);

  if (options.progress) options.progress("optimizing stretch");
  const mesh::Stopwatch t_opt;
  StretchOptimizationOptions so = options.optimization;
  if (so.threads == 0) so.threads = options.threads;
  optimize_stretch(out.mesh, out.clustering, out.borders, out.rectangles, out.corner_uv, so);
  out.stats.stretch_optimized = chart_stretch(out);
  out.stats.seconds_optimization = t_opt.seconds();

  out.stats.seconds_total = start.seconds();
  return out;
}

param::StretchSummary chart_stretch(const ChartSet& c) {
  std::vector<std::array<Eigen::Vector3d, 3>> p(c.mesh.num_faces());
  for (Face f : c.mesh.faces()) {
    const auto vs = c.mesh.vertices(f);
    for (int j = 0; j < 3; ++j) p[f.idx()][j] = c.mesh.position(vs[j]);
  }
  return param::stretch_summary(p, c.corner_uv);
}

}  // namespace rectatlas::chart
