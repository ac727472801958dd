#pragma once
// The statistics `rectatlas info` and `rectatlas demo` report, as JSON and as text.

#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/repair.h>

#include <nlohmann/json.hpp>

#include <string>

namespace rectatlas::cli {

//! V/E/F, components, boundary loops, genus, bounding box, area, edge lengths, and, when given,
//! what repair found and changed.
nlohmann::json mesh_report(const Mesh& mesh, const mesh::RepairReport* repair);

//! The same report for people: aligned "name  value" lines.
std::string format_report(const nlohmann::json& report);

}  // namespace rectatlas::cli
