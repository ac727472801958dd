#include "errors.h"

#include <rectatlas/mesh/error.h>

namespace rectatlas::python {

void register_errors(py::module_& m) {
  // The classes live in Python so that they can derive from both Error and ValueError.
  const py::module_ errors = py::module_::import("rectatlas._errors");
  m.attr("Error") = errors.attr("Error");
  m.attr("UsageError") = errors.attr("UsageError");
  m.attr("InputError") = errors.attr("InputError");
  m.attr("MethodError") = errors.attr("MethodError");
  // pybind11's translator type takes the exception_ptr by value.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr failure) {
    if (!failure) return;
    const auto raise = [](const char* name, const char* what) {
      const py::object type = py::module_::import("rectatlas._errors").attr(name);
      PyErr_SetString(type.ptr(), what);
    };
    try {
      std::rethrow_exception(failure);
    } catch (const UsageError& e) {
      raise("UsageError", e.what());
    } catch (const InputError& e) {
      raise("InputError", e.what());
    } catch (const MethodError& e) {
      raise("MethodError", e.what());
    } catch (const Error& e) {
      raise("Error", e.what());
    }
  });
}

ProgressHook::ProgressHook(const py::object& callback)
    // The last copy may go on a thread without the GIL: it takes the GIL to drop the reference.
    : callback_(new py::object(callback), [](py::object* p) {
        const py::gil_scoped_acquire gil;
        delete p;
      }) {}

void ProgressHook::operator()(const std::string& stage, double fraction) const {
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  if (callback_->is_none()) return;
  (*callback_)(stage, fraction < 0.0 ? py::object(py::none()) : py::object(py::float_(fraction)));
}

}  // namespace rectatlas::python
