// rectatlas.read_mesh: a mesh file read and repaired as the CLI does, as arrays.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/closest_point.h>
#include <rectatlas/mesh/error.h>

#include <mesh_report.h>

#include "bindings.h"
#include "convert.h"

namespace rectatlas::python {
namespace {

// clang-tidy sees nlohmann::json's noexcept move constructor call its invariant assertion.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct MeshData {
  mesh::RepairResult repaired;
  std::vector<std::array<Index, 3>> faces;
  nlohmann::json report;
};

}  // namespace

mesh::RepairOptions repair_options(const py::object& weld, bool strict, std::string source) {
  mesh::RepairOptions o;
  o.strict = strict;
  o.source = std::move(source);
  if (!weld.is_none()) {
    o.weld_vertices = true;
    o.weld_tolerance = weld.cast<double>();
    if (!(o.weld_tolerance >= 0.0 && o.weld_tolerance <= 1.0))
      throw UsageError(
          "weld: the tolerance must be in [0, 1] (a fraction of the bounding-box "
          "diagonal), or None for no welding");
  }
  return o;
}

void bind_mesh(py::module_& m) {
  py::class_<MeshData, std::shared_ptr<MeshData>>(
      m, "Mesh",
      "A mesh as rectatlas reads and repairs it (rectatlas.read_mesh). Unpacks as "
      "(vertices, faces).")
      .def_property_readonly(
          "vertices",
          [](const py::object& self) {
            return view_rows(self.cast<const MeshData&>().repaired.mesh.positions(), self);
          },
          "(n, 3) float64, read-only, no copy")
      .def_property_readonly(
          "faces",
          [](const py::object& self) {
            return view_triangles(self.cast<const MeshData&>().faces, self);
          },
          "(m, 3) uint32, read-only, no copy; counter-clockwise seen from outside")
      .def_property_readonly(
          "source_vertex", vector_property<MeshData>([](const MeshData& d) -> const auto& {
            return d.repaired.source_vertex;
          }),
          "(n,) uint32: per vertex, the file's vertex it is (copies made by splitting a "
          "non-manifold vertex share one)")
      .def_property_readonly(
          "source_face", vector_property<MeshData>([](const MeshData& d) -> const auto& {
            return d.repaired.source_face;
          }),
          "(m,) uint32: per triangle, the file's face it comes from (polygons are "
          "triangulated)")
      .def_property_readonly(
          "report", [](const MeshData& d) { return to_python(d.report); },
          "dict: what `rectatlas info` reports: counts, genus, bounding box, edge lengths, "
          "and under 'input' and 'repairs' what the file had and what repair changed")
      .def("__iter__",
           [](const py::object& self) {
             return py::iter(py::make_tuple(self.attr("vertices"), self.attr("faces")));
           })
      .def("__repr__", [](const MeshData& d) {
        return "<rectatlas.Mesh " + std::to_string(d.repaired.mesh.num_vertices()) + " vertices, " +
               std::to_string(d.faces.size()) + " faces>";
      });

  m.def(
      "read_mesh",
      [](const std::string& path, const py::object& weld, bool strict) {
        const mesh::RepairOptions repair = repair_options(weld, strict, path);
        auto data = std::make_shared<MeshData>();
        {
          const py::gil_scoped_release release;
          data->repaired = io::read_mesh(path, {}, repair);
          data->faces = mesh::mesh_triangles(data->repaired.mesh);
          data->report = cli::mesh_report(data->repaired.mesh, &data->repaired.report);
          data->report["file"] = path;
        }
        return data;
      },
      py::arg("path"), py::kw_only(), py::arg("weld") = py::none(), py::arg("strict") = false,
      "Reads an OBJ, PLY, OFF or STL file and repairs it as `rectatlas` does (triangulated, "
      "non-manifold vertices split, orientation made consistent, degenerate and duplicate "
      "faces dropped). weld: merge vertices within this fraction of the bounding-box diagonal "
      "(0: identical positions only; None: no welding). strict: raise InputError instead of "
      "changing the surface. Raises InputError naming the file and line of what is wrong.");
}

}  // namespace rectatlas::python
