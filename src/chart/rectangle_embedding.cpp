#include <rectatlas/chart/embed.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/geometry2d.h>
#include <rectatlas/mesh/stopwatch.h>
#include <rectatlas/param/stretch.h>

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include <rectatlas/mesh/parallel.h>
#include <rectatlas/param/embedding_system.h>
#include "chart/clustering_editor.h"
#include "chart/cut_surface.h"
#include "chart/embedding_cache.h"
#include "chart/loop_walk.h"

namespace rectatlas::chart {
namespace {

// The sides of the rectangle a boundary offset lies on (bits 0..3: bottom, right, top, left);
// a corner lies on two.
unsigned sides_of(double offset, std::int64_t w, std::int64_t h) {
  const double p = 2.0 * static_cast<double>(w + h);
  const double c[4] = {0.0, static_cast<double>(w), static_cast<double>(w + h),
                       static_cast<double>(2 * w + h)};
  unsigned bits = 0;
  for (int s = 0; s < 4; ++s) {
    const double a = c[s], b = s == 3 ? p : c[s + 1];
    if (offset >= a - 1e-9 && offset <= b + 1e-9) bits |= 1U << s;
  }
  if (offset <= 1e-9 || offset >= p - 1e-9) bits |= 1U | (1U << 3);
  return bits;
}

// Texel offset along its chart's loop of every boundary node; -1 for interior nodes.
std::vector<double> boundary_offsets(const Mesh& mesh, const Borders& borders,
                                     const detail::CutSurface& cut) {
  std::vector<double> offset(cut.num_nodes(), -1.0);
  for (Index k = 0; k < borders.loops.size(); ++k)
    for (const detail::Position& x : detail::positions(mesh, borders, k))
      offset[cut.node_leaving(mesh, x.out)] = x.offset;
  return offset;
}

// One chart as a stand-alone disk for embed_disk().
// `in` holds what the solve reads (tris: per chart face, its disk vertices), which is also the
// key of the embedding cache; `disk` is built from it only when the chart is solved.
struct ChartDisk {
  Mesh disk;
  detail::DiskKey in;
};

ChartDisk make_disk(const Mesh& mesh, const cluster::Clustering& clustering, const Borders& borders,
                    const detail::CutSurface& cut, const std::vector<double>& offset,
                    const ChartRectangle& r, Index k, std::vector<Index>& local) {
  ChartDisk d;
  const auto& faces = clustering.clusters[k].faces;
  std::vector<Eigen::Vector3d> points;
  std::vector<Index> used;
  d.in.tris.reserve(faces.size());
  for (Face f : faces) {
    std::array<Index, 3> t{};
    for (Index j = 0; j < 3; ++j) {
      const Index n = cut.corner_node[3 * f.idx() + j];
      if (local[n] == kInvalidIndex) {
        local[n] = static_cast<Index>(points.size());
        points.push_back(mesh.position(cut.node_vertex[n]));
        used.push_back(n);
      }
      t[j] = local[n];
    }
    d.in.tris.push_back(t);
  }
  d.in.points = std::move(points);
  for (const detail::Position& x : detail::positions(mesh, borders, k)) {
    const Index n = cut.node_leaving(mesh, x.out);
    d.in.boundary.push_back(Vertex(local[n]));
    d.in.boundary_uv.push_back(rectangle_point(offset[n], r.width, r.height));
  }
  for (Index n : used) local[n] = kInvalidIndex;
  return d;
}

// The half-edge mesh of a disk, built only for the charts that are solved (not reused); the
// caller names the chart in the message.
void build_disk_mesh(ChartDisk& d) {
  try {
    d.disk = Mesh::from_triangles(d.in.points, d.in.tris);
  } catch (const InputError& e) {
    throw MethodError(fmt::format("its cut surface is not a manifold disk ({})", e.what()));
  }
}

param::StretchSummary disk_stretch(const ChartDisk& d, const std::vector<Eigen::Vector2d>& uv,
                                   std::vector<std::array<Eigen::Vector3d, 3>>& p,
                                   std::vector<std::array<Eigen::Vector2d, 3>>& q) {
  p.resize(d.in.tris.size());
  q.resize(d.in.tris.size());
  for (std::size_t i = 0; i < d.in.tris.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      p[i][j] = d.disk.position(Vertex(d.in.tris[i][j]));
      q[i][j] = uv[d.in.tris[i][j]];
    }
  return param::stretch_summary(p, q);
}

// §5.3 then the relaxation of Yoshizawa et al. 2004: re-solve with each neighbour's weight
// divided by its local stretch, so under-sampled regions pull harder and grow; keep the best.
param::EmbeddingResult embed_relaxed(const ChartDisk& d, const RectangleEmbeddingOptions& o,
                                     const param::EmbeddingOptions& base, std::size_t& kept) {
  param::detail::EmbeddingSystem system(d.disk, d.in.boundary, d.in.boundary_uv, base);
  param::EmbeddingResult best = system.solve({});
  std::vector<std::array<Eigen::Vector3d, 3>> p;
  std::vector<std::array<Eigen::Vector2d, 3>> q;
  // Solves compare by collapsed faces first (a region squeezed into a thin bay of the boundary
  // collapses numerically; the relaxation inflates it), then by L2 stretch.
  const auto score = [&](const param::EmbeddingResult& e) {
    return std::pair<std::size_t, double>(e.degenerate.size(), disk_stretch(d, e.uv, p, q).l2);
  };
  auto best_score = score(best);
  if (o.relaxation_iterations <= 0 || best.interior_vertices == 0) return best;
  std::vector<double> divisor(d.disk.num_vertices(), 1.0);
  std::vector<double> num(d.disk.num_vertices()), den(d.disk.num_vertices());
  const param::EmbeddingResult* current = &best;
  param::EmbeddingResult trial;
  // While faces are collapsed, keep relaxing past the usual count, up to this many solves.
  for (int it = 0; it < 4 * o.relaxation_iterations; ++it) {
    if (it >= o.relaxation_iterations && best_score.first == 0) break;
    std::fill(num.begin(), num.end(), 0.0);
    std::fill(den.begin(), den.end(), 0.0);
    for (std::size_t i = 0; i < d.in.tris.size(); ++i) {
      std::array<Eigen::Vector2d, 3> uv;
      for (int j = 0; j < 3; ++j) uv[j] = current->uv[d.in.tris[i][j]];
      const param::FaceStretch s = param::face_stretch(p[i], uv);
      if (s.surface_area <= 0.0) continue;
      // A collapsed face counts as very stretched: its vertices must spread out.
      const double l2 = std::isfinite(s.l2) ? s.l2 : 1e6;
      for (Index v : d.in.tris[i]) {
        num[v] += l2 * l2 * s.surface_area;
        den[v] += s.surface_area;
      }
    }
    for (std::size_t v = 0; v < num.size(); ++v) {
      const double sigma = den[v] > 0.0 ? std::sqrt(num[v] / den[v]) : 1.0;
      if (std::isfinite(sigma) && sigma > 0.0) divisor[v] *= std::pow(sigma, o.relaxation_power);
    }
    // Divisors only matter relative to each other; keep them in a safe floating range.
    double lo = divisor[0], hi = lo;
    for (double x : divisor) lo = std::min(lo, x), hi = std::max(hi, x);
    const double mid = std::sqrt(lo * hi);
    for (double& x : divisor) x = std::clamp(x / mid, 1e-150, 1e150);
    trial = system.solve(divisor);
    const auto trial_score = score(trial);
    if (!(trial_score < best_score)) break;
    best_score = trial_score;
    best = std::move(trial);
    current = &best;
    ++kept;
  }
  return best;
}

}  // namespace

Eigen::Vector2d rectangle_point(double offset, std::int64_t w, std::int64_t h) {
  const double width = static_cast<double>(w), height = static_cast<double>(h);
  if (offset <= width) return {offset, 0.0};
  if (offset <= width + height) return {width, offset - width};
  if (offset <= 2.0 * width + height) return {2.0 * width + height - offset, height};
  return {0.0, 2.0 * (width + height) - offset};
}

RectangleEmbedding embed_charts(Mesh& mesh, cluster::Clustering& clustering, const Borders& borders,
                                const CornerResult& corners,
                                const RectangleEmbeddingOptions& options) {
  return detail::embed_charts_cached(mesh, clustering, borders, corners, options, nullptr);
}

namespace detail {

RectangleEmbedding embed_charts_cached(Mesh& mesh, cluster::Clustering& clustering,
                                       const Borders& borders, const CornerResult& corners,
                                       const RectangleEmbeddingOptions& options,
                                       EmbeddingCache* cache) {
  const mesh::Stopwatch start;
  if (!corners.ok) throw UsageError("embed_charts: the corners were not placed: " + corners.reason);
  if (options.threads < 0) throw UsageError("embed_charts: threads must be >= 0");
  RectangleEmbedding out;
  const std::size_t charts = borders.loops.size();
  tbb::task_arena arena(mesh::arena_threads(options.threads));

  // §5.3: split crossing edges, whose two ends would land on one side of the rectangle.
  detail::CutSurface cut;
  arena.execute([&] { cut = detail::build_cut_surface(mesh, clustering); });
  std::vector<double> offset = boundary_offsets(mesh, borders, cut);
  {
    std::vector<Edge> crossing;
    for (Edge e : mesh.edges()) {
      if (!detail::glued(mesh, clustering, e)) continue;
      const Halfedge h = mesh.halfedge(e, 0);
      const Face f = mesh.face(h);
      const double oa = offset[cut.node(mesh, f, mesh.from_vertex(h))];
      const double ob = offset[cut.node(mesh, f, mesh.to_vertex(h))];
      if (oa < 0.0 || ob < 0.0) continue;
      const ChartRectangle& r = corners.charts[clustering.face_cluster[f.idx()]];
      if ((sides_of(oa, r.width, r.height) & sides_of(ob, r.width, r.height)) != 0)
        crossing.push_back(e);
    }
    if (!crossing.empty()) {
      detail::ClusteringEditor editor(mesh, clustering);
      for (Edge e : crossing) editor.split_edge(e, 0.5);
      editor.commit();
      arena.execute([&] { cut = detail::build_cut_surface(mesh, clustering); });
      offset = boundary_offsets(mesh, borders, cut);
    }
    out.crossing_edges_split = crossing.size();
  }

  std::vector<ChartDisk> disks(charts);
  // Disks solved in the previous round are looked up first, before any is solved.
  std::vector<std::uint64_t> hashes(cache != nullptr ? charts : 0);
  std::vector<const detail::EmbeddingCache::Solved*> reused(charts, nullptr);
  {
    // A node is in one chart, so the charts' disks fill disjoint entries of `local`.
    std::vector<Index> local(cut.num_nodes(), kInvalidIndex);
    arena.execute([&] {
      mesh::parallel_for(static_cast<Index>(charts), 1, [&](Index k) {
        disks[k] = make_disk(mesh, clustering, borders, cut, offset, corners.charts[k], k, local);
        if (cache == nullptr) return;
        hashes[k] = hash_of(disks[k].in);
        reused[k] = cache->find(disks[k].in, hashes[k]);
      });
    });
  }
  out.corner_uv.assign(mesh.num_faces(), {});
  std::vector<std::size_t> kept(charts, 0);
  std::vector<std::exception_ptr> errors(charts);
  std::vector<std::vector<Eigen::Vector2d>> solved_uv(hashes.size());
  const auto solve = [&](std::size_t k) {
    try {
      const auto& faces = clustering.clusters[k].faces;
      if (reused[k] != nullptr) {
        kept[k] = reused[k]->relaxation_steps_kept;
        for (std::size_t i = 0; i < faces.size(); ++i)
          for (int j = 0; j < 3; ++j)
            out.corner_uv[faces[i].idx()][j] = reused[k]->uv[disks[k].in.tris[i][j]];
        return;
      }
      build_disk_mesh(disks[k]);
      param::EmbeddingResult e = embed_relaxed(disks[k], options, options.embedding, kept[k]);
      // Thin bays of a badly shaped chart can collapse numerically under the shape-preserving
      // weights; Tutte's uniform weights spread such regions more evenly.
      if (!e.degenerate.empty() && options.embedding.weights != param::EmbeddingWeights::kUniform) {
        param::EmbeddingOptions uniform = options.embedding;
        uniform.weights = param::EmbeddingWeights::kUniform;
        param::EmbeddingResult u = embed_relaxed(disks[k], options, uniform, kept[k]);
        if (u.degenerate.size() < e.degenerate.size()) e = std::move(u);
      }
      for (std::size_t i = 0; i < faces.size(); ++i)
        for (int j = 0; j < 3; ++j) out.corner_uv[faces[i].idx()][j] = e.uv[disks[k].in.tris[i][j]];
      if (cache != nullptr) solved_uv[k] = std::move(e.uv);
    } catch (const Error& e) {
      errors[k] = std::make_exception_ptr(MethodError(fmt::format("chart {}: {}", k, e.what())));
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  arena.execute([&] { mesh::parallel_for(charts, 1, solve); });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  for (std::size_t x : kept) out.relaxation_steps_kept += x;
  if (cache != nullptr) {
    for (std::size_t k = 0; k < charts; ++k) {
      if (reused[k] != nullptr) {
        ++cache->hits;
        solved_uv[k] = reused[k]->uv;
      }
      cache->keep(std::move(disks[k].in), hashes[k], {std::move(solved_uv[k]), kept[k]});
    }
    cache->next_round();
  }

  for (Face f : mesh.faces()) {
    const auto& u = out.corner_uv[f.idx()];
    const double a2 = mesh::orient2(u[0], u[1], u[2]);
    if (!(a2 > 0.0)) {
      ++out.flipped;
    } else if (a2 < 2e-3) {
      ++out.slivers;
    }
  }
  out.seconds = start.seconds();
  return out;
}

}  // namespace detail

}  // namespace rectatlas::chart
