// rectatlas.read_exr: the EXR images the CLI writes, read back as arrays.

#include <rectatlas/mesh/error.h>

#include <tinyexr.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include <pybind11/numpy.h>

#include "bindings.h"

namespace rectatlas::python {

void bind_exr(py::module_& m) {
  m.def(
      "read_exr",
      [](const std::string& path) {
        float* rgba = nullptr;
        int width = 0, height = 0;
        const char* error = nullptr;
        int status = 0;
        {
          const py::gil_scoped_release release;
          status = LoadEXR(&rgba, &width, &height, path.c_str(), &error);
        }
        if (status != TINYEXR_SUCCESS) {
          const std::string why = error != nullptr ? error : "cannot read the image";
          if (error != nullptr) FreeEXRErrorMessage(error);
          throw InputError(path, 0, "", why);
        }
        py::array_t<float> out(
            {static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{4}});
        std::memcpy(
            out.mutable_data(), rgba,
            sizeof(float) * 4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
        std::free(rgba);
        return out;
      },
      py::arg("path"),
      "Reads an OpenEXR image (positions.exr, normals.exr, distance.exr, pattern.exr, ...) as "
      "an (H, W, 4) float32 RGBA array, rows top first as stored. A geometry image has the "
      "coordinates in RGB and the chart mask in A. Raises InputError for an unreadable file.");
}

}  // namespace rectatlas::python
