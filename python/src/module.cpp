// rectatlas._rectatlas: the compiled half of the Python package (python/rectatlas/__init__.py
// re-exports it). docs/python.md describes the API.

#include <rectatlas/version.h>

#include "bindings.h"
#include "errors.h"

PYBIND11_MODULE(_rectatlas, m) {
  using namespace rectatlas::python;
  m.doc() = "rectatlas: rectangular multi-chart geometry images (Carr et al., SGP 2006)";
  m.attr("__version__") = rectatlas::kVersion;
  register_errors(m);
  bind_mesh(m);
  bind_atlas(m);
  bind_pde(m);
  bind_surface(m);
  bind_exr(m);
  bind_batch(m);
}
