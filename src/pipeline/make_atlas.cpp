#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/refine.h>
#include <rectatlas/pipeline/make_atlas.h>

#include <fmt/format.h>

#include <exception>
#include <optional>
#include <utility>

#include "pipeline/canonical_frame.h"

namespace rectatlas {
namespace {

void stage(const AtlasOptions& options, const std::string& name) {
  if (options.progress) options.progress(name);
}

// One atlas on `mesh` as it is.
AtlasResult atlas_of(const Mesh& mesh, const AtlasOptions& options,
                     const cluster::Clustering* given) {
  AtlasResult r;
  std::optional<cluster::Clustering> own;
  if (given == nullptr) {
    own = cluster::cluster(mesh, options.cluster);
    if (const std::string problem = cluster::check_clustering(mesh, *own); !problem.empty())
      throw MethodError("clustering is invalid: " + problem);
  }
  const cluster::Clustering& clusters = given != nullptr ? *given : *own;
  r.seconds_cluster = clusters.stats.seconds_total;
  r.charts = chart::parameterize(mesh, clusters, options.chart);
  stage(options, "packing");
  r.atlas = atlas::pack(r.charts.rectangles, options.pack);
  // Never hand out a broken atlas: invariants 1–4 of docs/architecture.md first.
  if (const std::string problem = chart::check_chart_set(r.charts); !problem.empty())
    throw MethodError("the charts break an invariant: " + problem);
  if (const std::string problem = atlas::check_atlas(r.charts.rectangles, r.atlas);
      !problem.empty())
    throw MethodError("the packing breaks an invariant: " + problem);
  r.metrics = atlas::metrics(r.charts, r.atlas);
  return r;
}

// The atlas on `mesh` with its edges longer than max_edge bisected, within the face budget.
AtlasResult refined_atlas(const Mesh& mesh, double max_edge, const AtlasOptions& options) {
  stage(options, "refining");
  Mesh fine = mesh;
  const mesh::RefineResult split = mesh::bisect_long_edges(
      fine, {.max_length = max_edge, .max_faces = mesh::refine_face_budget(mesh.num_faces())});
  AtlasResult r = atlas_of(fine, options, nullptr);
  r.mesh = std::move(fine);
  r.refine.refined = true;
  r.refine.max_edge = max_edge;
  r.refine.split = split;
  r.refine.faces_before = mesh.num_faces();
  return r;
}

// make_atlas() on a mesh in its canonical frame.
AtlasResult atlas_in_frame(const Mesh& mesh, const AtlasOptions& options,
                           const cluster::Clustering* clustering) {
  const double refine = options.refine;
  // What the choice saw, for every result; refined_atlas() fills in what the bisection did.
  RefineReport seen;
  seen.mean_longest_edge = mesh::mean_longest_edge(mesh);
  seen.chart_radius = cluster::chart_radius(mesh, options.cluster);
  const auto finish = [&](AtlasResult r) {
    r.refine.mean_longest_edge = seen.mean_longest_edge;
    r.refine.chart_radius = seen.chart_radius;
    r.refine.coarse = seen.coarse;
    r.refine.compared = seen.compared;
    r.refine.te_unrefined = seen.te_unrefined;
    r.refine.te_refined = seen.te_refined;
    if (!r.refine.refined) r.mesh = mesh;
    return r;
  };
  if (clustering != nullptr || refine == 0.0) return finish(atlas_of(mesh, options, clustering));
  if (refine > 0.0) return finish(refined_atlas(mesh, refine * seen.chart_radius, options));
  seen.coarse = seen.mean_longest_edge > kCoarseRatio * seen.chart_radius &&
                options.cluster.max_chart_radius > 0.0;
  if (!seen.coarse) return finish(atlas_of(mesh, options, nullptr));

  // Triangles large against the charts are Phase II's weakest case, and bisecting their long
  // edges helps most such meshes (spot, a UV sphere, a polygon's fan of slivers: all below SE
  // 0.82 as they are) but not all (a fanned disc at 0.86, a 12-triangle box at 1; docs/chart.md).
  // So the atlas as it is comes first and is kept at kAutoRefineKeepSE or more; else the refined
  // one (of at most refine_face_budget() faces, so it costs a bounded multiple of the first) is
  // made too, and the one of higher TE is kept. Either may fail on its own, only both failing
  // fails.
  std::optional<AtlasResult> plain, fine;
  std::exception_ptr failure;
  try {
    plain = atlas_of(mesh, options, nullptr);
    seen.te_unrefined = plain->metrics.texture_efficiency;
    if (plain->metrics.stretch_efficiency >= kAutoRefineKeepSE) return finish(std::move(*plain));
  } catch (const MethodError&) {
    failure = std::current_exception();
  }
  seen.compared = true;
  try {
    fine = refined_atlas(mesh, kAutoRefineRatio * seen.chart_radius, options);
    seen.te_refined = fine->metrics.texture_efficiency;
  } catch (const MethodError&) {
    if (!plain) std::rethrow_exception(failure);
  }
  const bool keep_fine =
      fine && (!plain || fine->metrics.texture_efficiency > plain->metrics.texture_efficiency);
  return finish(std::move(keep_fine ? *fine : *plain));
}

}  // namespace

AtlasResult make_atlas(const Mesh& mesh, const AtlasOptions& options,
                       const cluster::Clustering* clustering) {
  const double refine = options.refine;
  if (!(refine == kAutoRefine || (refine >= 0.0 && refine <= 100.0)))
    throw UsageError(
        fmt::format("the refinement ratio {} must be kAutoRefine or in [0, 100]", refine));
  detail::CanonicalFrame frame = detail::canonical_frame(mesh);
  const Mesh canonical = detail::to_canonical(mesh, frame);
  std::optional<cluster::Clustering> given;
  if (clustering != nullptr) given = detail::clustering_to_canonical(*clustering, frame);
  AtlasResult r = atlas_in_frame(canonical, detail::options_to_canonical(options, frame),
                                 given ? &*given : nullptr);
  detail::from_canonical(r, mesh, frame);
  return r;
}

}  // namespace rectatlas
