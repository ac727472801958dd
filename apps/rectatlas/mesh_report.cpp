#include "mesh_report.h"

#include <rectatlas/mesh/geometry.h>
#include <rectatlas/mesh/topology.h>

#include <fmt/format.h>

namespace rectatlas::cli {
namespace {

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json mesh_report(const Mesh& mesh, const mesh::RepairReport* repair) {
  const mesh::Topology topo = mesh::topology(mesh);
  const mesh::BoundingBox box = mesh::bounding_box(mesh);
  const mesh::EdgeLengthStats lengths = mesh::edge_length_stats(mesh);
  nlohmann::json j;
  j["vertices"] = mesh.num_vertices();
  j["edges"] = mesh.num_edges();
  j["faces"] = mesh.num_faces();
  j["components"] = topo.components.size();
  j["boundary_loops"] = topo.boundary_loops;
  j["boundary_edges"] = topo.boundary_edges;
  j["genus"] = topo.genus;
  long chi = 0;
  for (const auto& c : topo.components) chi += c.euler_characteristic;
  j["euler_characteristic"] = chi;
  j["isolated_vertices"] = topo.isolated_vertices;
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& c : topo.components)
    comps.push_back({{"vertices", c.vertices},
                     {"edges", c.edges},
                     {"faces", c.faces},
                     {"boundary_loops", c.boundary_loops},
                     {"euler_characteristic", c.euler_characteristic},
                     {"genus", c.genus}});
  j["per_component"] = comps;
  j["bounding_box"] = {
      {"min", vec3(box.min)}, {"max", vec3(box.max)}, {"diagonal", box.diagonal()}};
  j["area"] = mesh::total_area(mesh);
  j["edge_length"] = {{"min", lengths.min},
                      {"mean", lengths.mean},
                      {"median", lengths.median},
                      {"max", lengths.max}};
  if (repair != nullptr) {
    const mesh::ValidationReport& in = repair->input;
    j["input"] = {{"vertices", in.vertices},
                  {"referenced_vertices", in.referenced_vertices},
                  {"faces", in.faces},
                  {"polygons", in.polygons},
                  {"repeated_index_faces", in.repeated_index_faces},
                  {"zero_area_faces", in.zero_area_faces},
                  {"duplicate_faces", in.duplicate_faces},
                  {"nonmanifold_edges", in.nonmanifold_edges},
                  {"nonmanifold_vertices", in.nonmanifold_vertices},
                  {"inconsistent_edges", in.inconsistent_edges}};
    j["repairs"] = {{"triangles_from_polygons", repair->triangles_from_polygons},
                    {"polygons_triangulated_as_fans", repair->polygons_triangulated_as_fans},
                    {"faces_removed", repair->faces_removed},
                    {"vertices_welded", repair->vertices_welded},
                    {"unreferenced_vertices_removed", repair->unreferenced_vertices_removed},
                    {"vertices_added_by_split", repair->vertices_added_by_split},
                    {"faces_flipped", repair->faces_flipped},
                    {"components_reoriented", repair->components_reoriented}};
    // As in RepairReport: "warnings" holds every line, the reader's first, and "read_warnings"
    // the reader's alone, so that a reader of the report can tell them from the repairs.
    j["warnings"] = repair->warnings;
    j["read_warnings"] = repair->read_warnings;
  }
  return j;
}

std::string format_report(const nlohmann::json& j) {
  std::string out;
  const auto line = [&](const std::string& name, const std::string& value) {
    out += fmt::format("{:<22}{}\n", name, value);
  };
  if (j.contains("file")) line("file", j["file"].get<std::string>());
  if (j.contains("input")) {
    const auto& in = j["input"];
    line("input", fmt::format("{} vertices ({} referenced), {} faces ({} polygons)",
                              in["vertices"].get<std::size_t>(),
                              in["referenced_vertices"].get<std::size_t>(),
                              in["faces"].get<std::size_t>(), in["polygons"].get<std::size_t>()));
    line("non-manifold",
         fmt::format("{} edges, {} vertices", in["nonmanifold_edges"].get<std::size_t>(),
                     in["nonmanifold_vertices"].get<std::size_t>()));
    line("inconsistent edges", std::to_string(in["inconsistent_edges"].get<std::size_t>()));
  }
  line("vertices", std::to_string(j["vertices"].get<std::size_t>()));
  line("edges", std::to_string(j["edges"].get<std::size_t>()));
  line("faces", std::to_string(j["faces"].get<std::size_t>()));
  line("components", std::to_string(j["components"].get<std::size_t>()));
  line("boundary loops", fmt::format("{} ({} edges)", j["boundary_loops"].get<std::size_t>(),
                                     j["boundary_edges"].get<std::size_t>()));
  line("genus", std::to_string(j["genus"].get<long>()));
  line("euler characteristic", std::to_string(j["euler_characteristic"].get<long>()));
  const auto& box = j["bounding_box"];
  line("bounding box", fmt::format("[{:.6g}, {:.6g}, {:.6g}] .. [{:.6g}, {:.6g}, {:.6g}]",
                                   box["min"][0].get<double>(), box["min"][1].get<double>(),
                                   box["min"][2].get<double>(), box["max"][0].get<double>(),
                                   box["max"][1].get<double>(), box["max"][2].get<double>()));
  line("diagonal", fmt::format("{:.6g}", box["diagonal"].get<double>()));
  line("area", fmt::format("{:.6g}", j["area"].get<double>()));
  const auto& el = j["edge_length"];
  line("edge length",
       fmt::format("min {:.4g}  mean {:.4g}  median {:.4g}  max {:.4g}", el["min"].get<double>(),
                   el["mean"].get<double>(), el["median"].get<double>(), el["max"].get<double>()));
  if (j.contains("warnings")) {
    // The reader's notes (an unknown OBJ keyword) are not repairs: they get a line of their own.
    const auto& w = j["warnings"];
    const std::size_t read = j.contains("read_warnings") ? j["read_warnings"].size() : 0;
    std::string notes, repairs;
    for (std::size_t i = 0; i < w.size(); ++i) {
      std::string& joined = i < read ? notes : repairs;
      joined += (joined.empty() ? "" : "; ") + w[i].get<std::string>();
    }
    if (!notes.empty()) line("warnings", notes);
    line("repairs", repairs.empty() ? "none" : repairs);
  }
  if (j.contains("seconds")) {
    std::string times;
    for (const auto& [k, v] : j["seconds"].items())
      times += fmt::format("{}{} {:.3f}", times.empty() ? "" : ", ", k, v.get<double>());
    line("seconds", times);
  }
  return out;
}

}  // namespace rectatlas::cli
