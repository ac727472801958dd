#include "atlas_report.h"

#include <rectatlas/chart/border_table.h>

#include <sys/resource.h>

namespace rectatlas::cli {
namespace {

// Per chart, its border runs (chart_border_table.h): what a halo copy needs without the mesh.
nlohmann::json borders_json(const chart::BorderTable& table) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::vector<chart::BorderRun>& runs : table) {
    nlohmann::json chart_runs = nlohmann::json::array();
    for (const chart::BorderRun& r : runs) {
      nlohmann::json run = {{"side", chart::side_name(r.side)},
                            {"begin", r.begin},
                            {"texels", r.texels},
                            {"segment", r.segment}};
      if (r.neighbour == kInvalidIndex) {
        run["neighbour"] = nullptr;
      } else {
        run["neighbour"] = r.neighbour;
        run["neighbour_side"] = chart::side_name(r.neighbour_side);
        run["neighbour_begin"] = r.neighbour_begin;
        run["reversed"] = r.reversed;
      }
      chart_runs.push_back(run);
    }
    out.push_back(chart_runs);
  }
  return out;
}

}  // namespace

// Linux reports ru_maxrss in KiB; it is /proc/self/status's VmHWM.
double peak_rss_mb() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

nlohmann::json atlas_json(const chart::ChartSet& cs, const atlas::Atlas& a, const atlas::Metrics& m,
                          const AtlasOptions& o) {
  nlohmann::json j;
  j["format"] = "rectatlas-atlas";
  j["version"] = 1;
  j["width"] = a.width;
  j["height"] = a.height;
  j["gamma"] = cs.gamma;
  nlohmann::json charts = nlohmann::json::array();
  for (std::size_t k = 0; k < cs.rectangles.size(); ++k)
    charts.push_back({{"id", k},
                      {"x", a.charts[k].x},
                      {"y", a.charts[k].y},
                      {"w", cs.rectangles[k].width},
                      {"h", cs.rectangles[k].height},
                      {"rotated", a.charts[k].rotated},
                      {"texture", a.charts[k].texture},
                      {"faces", cs.clustering.clusters[k].faces.size()}});
  j["charts"] = charts;
  // One entry, width × height, for a single atlas; one per chart with --per-chart-textures.
  nlohmann::json textures = nlohmann::json::array();
  for (const atlas::TextureSize& t : a.textures)
    textures.push_back({{"width", t.width}, {"height", t.height}});
  if (a.textures.empty()) textures.push_back({{"width", a.width}, {"height", a.height}});
  j["textures"] = textures;
  const chart::ChartStats& s = cs.stats;
  j["metrics"] = {{"stretch_efficiency", m.stretch_efficiency},
                  {"packing_efficiency", m.packing_efficiency},
                  {"texture_efficiency", m.texture_efficiency},
                  {"l2_stretch", m.l2_stretch},
                  {"max_stretch", m.max_stretch},
                  {"stretch_efficiency_before_optimization", s.stretch_embedded.efficiency},
                  {"max_stretch_before_optimization", s.stretch_embedded.max_linf}};
  nlohmann::json segments = nlohmann::json::array();
  for (const chart::Segment& sg : cs.borders.segments)
    segments.push_back(
        {{"chart", sg.chart},
         {"other_chart", sg.other_chart == kInvalidIndex ? nlohmann::json(nullptr)
                                                         : nlohmann::json(sg.other_chart)},
         {"texels", sg.texels},
         {"edges", sg.halfedges.size()}});
  j["segments"] = segments;
  j["borders"] = borders_json(chart::border_table(cs));
  const chart::GammaChoice& g = s.gamma_choice;
  j["parameterization"] = {
      {"gamma_attempts", s.gamma_attempts},       {"gamma_first", g.gamma},
      {"requested_texels", g.requested_texels},   {"minimum_texels", g.minimum_texels},
      {"resolution_raised", g.resolution_raised}, {"length_capped", g.length_capped},
      {"charts_widened", s.charts_widened},       {"vertices_faired", s.vertices_faired},
      {"vertices_inserted", s.vertices_inserted}, {"crossing_edges_split", s.crossing_edges_split},
      {"split_rounds", s.split_rounds},           {"charts_split", s.charts_split},
      {"embeddings_reused", s.embeddings_reused}, {"faces", cs.mesh.num_faces()},
      {"vertices", cs.mesh.num_vertices()}};
  j["options"] = {{"resolution", o.chart.resolution},
                  {"texels_per_unit", o.chart.texels_per_unit},
                  {"relaxation_iterations", o.chart.embedding.relaxation_iterations},
                  {"corner_candidates", o.chart.corners.lower_left_candidates},
                  {"fair_borders", o.chart.fair_borders},
                  {"fair_turn", o.chart.fair_min_turn_degrees},
                  {"width_search", o.chart.corners.width_search},
                  {"corner_refine_rounds", o.chart.corners.refine_rounds},
                  {"corner_refine_width", o.chart.corners.refine_width},
                  {"optimization_sweeps", o.chart.optimization.sweeps},
                  {"gutter", o.pack.gutter},
                  {"square", o.pack.square},
                  {"power_of_two", o.pack.power_of_two},
                  {"allow_rotation", o.pack.allow_rotation},
                  {"max_aspect", o.pack.max_aspect},
                  {"per_chart_textures", o.pack.per_chart},
                  {"chart_size", o.cluster.max_chart_radius},
                  {"stretch_bound", o.cluster.criteria.stretch_bound},
                  {"feature_angle", o.cluster.criteria.feature_angle},
                  {"min_crease_length", o.cluster.criteria.min_crease_length},
                  {"smoothness_angle", o.cluster.criteria.smoothness_angle},
                  {"retry_smoothness_angle", o.cluster.criteria.retry_smoothness_angle}};
  return j;
}

}  // namespace rectatlas::cli
