#pragma once
// The parts of the module, each adding its classes and functions.

#include <rectatlas/mesh/repair.h>

#include <pybind11/pybind11.h>

#include <string>

namespace rectatlas::python {

namespace py = pybind11;

void bind_mesh(py::module_& m);
void bind_atlas(py::module_& m);
void bind_pde(py::module_& m);
void bind_surface(py::module_& m);
void bind_exr(py::module_& m);
void bind_batch(py::module_& m);

//! The repair options of read_mesh() and make_atlas(): weld None or a tolerance in [0, 1].
//! \throws UsageError for a tolerance out of range.
mesh::RepairOptions repair_options(const py::object& weld, bool strict, std::string source);

}  // namespace rectatlas::python
