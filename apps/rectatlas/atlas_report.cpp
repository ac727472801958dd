#include "atlas_report.h"

namespace rectatlas::cli {

nlohmann::json atlas_json(const chart::ChartSet& cs, const atlas::Atlas& a,
                          const atlas::Metrics& m, const AtlasOptions& o) {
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
                      {"faces", cs.clustering.clusters[k].faces.size()}});
  j["charts"] = charts;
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
    segments.push_back({{"chart", sg.chart},
                        {"other_chart", sg.other_chart == kInvalidIndex
                                            ? nlohmann::json(nullptr)
                                            : nlohmann::json(sg.other_chart)},
                        {"texels", sg.texels},
                        {"edges", sg.halfedges.size()}});
  j["segments"] = segments;
  j["parameterization"] = {{"gamma_attempts", s.gamma_attempts},
                           {"vertices_inserted", s.vertices_inserted},
                           {"crossing_edges_split", s.crossing_edges_split},
                           {"faces", cs.mesh.num_faces()},
                           {"vertices", cs.mesh.num_vertices()}};
  j["options"] = {{"resolution", o.chart.resolution},
                  {"texels_per_unit", o.chart.texels_per_unit},
                  {"relaxation_iterations", o.chart.embedding.relaxation_iterations},
                  {"optimization_sweeps", o.chart.optimization.sweeps},
                  {"gutter", o.pack.gutter},
                  {"chart_size", o.cluster.max_chart_radius},
                  {"stretch_bound", o.cluster.stretch_bound},
                  {"feature_angle", o.cluster.feature_angle},
                  {"smoothness_angle", o.cluster.smoothness_angle}};
  return j;
}

}  // namespace rectatlas::cli
