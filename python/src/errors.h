#pragma once
// rectatlas's exceptions as the Python classes of rectatlas/_errors.py, and the progress hook
// through which a long call reports to Python and notices Ctrl-C.

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

namespace rectatlas::python {

namespace py = pybind11;

//! Makes the module translate UsageError, InputError and MethodError (and any other
//! rectatlas::Error) into rectatlas.UsageError, InputError, MethodError and Error, with the
//! message the CLI prints after "rectatlas: error: ".
void register_errors(py::module_& m);

//! What a long call hands its stages: calls the user's callback, when there is one, with
//! (stage, fraction or None) under the GIL, and checks for a pending signal each time, so that
//! a KeyboardInterrupt (or any exception the callback raises) stops the call at the next stage.
//! Copies share the callback, so the library may copy the hook without the GIL. Called from
//! any thread; signals are only seen on the main one.
class ProgressHook {
 public:
  //! Made with the GIL held.
  explicit ProgressHook(const py::object& callback);
  //! \throws py::error_already_set holding the pending Python exception.
  void operator()(const std::string& stage, double fraction = -1.0) const;

 private:
  std::shared_ptr<py::object> callback_;
};

}  // namespace rectatlas::python
