#pragma once
// Reads an OpenEXR file back as float RGBA with tinyexr, as a user of the geometry images would.

#include <gtest/gtest.h>
#include <tinyexr.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace rectatlas::test {

struct Exr {
  int width = 0, height = 0;
  std::vector<float> rgba;  // row 0 at the top
};

//! The image, or an empty one after recording a test failure.
inline Exr load_exr(const std::filesystem::path& path) {
  Exr out;
  float* rgba = nullptr;
  const char* err = nullptr;
  if (LoadEXR(&rgba, &out.width, &out.height, path.string().c_str(), &err) != TINYEXR_SUCCESS) {
    ADD_FAILURE() << path << ": " << (err != nullptr ? err : "cannot load");
    if (err != nullptr) FreeEXRErrorMessage(err);
    return {};
  }
  out.rgba.assign(rgba, rgba + 4 * static_cast<std::size_t>(out.width) * out.height);
  std::free(rgba);
  return out;
}

}  // namespace rectatlas::test
