#include "output_dir.h"

#include <rectatlas/error.h>

#include <fmt/format.h>

#include "io/file.h"

namespace rectatlas::cli {

std::filesystem::path prepare_output_dir(const std::string& dir, const std::string& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!input.empty() && fs::exists(dir, ec) && fs::equivalent(dir, input, ec))
    throw UsageError(fmt::format("the output folder {} is the input file", dir));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError(fmt::format("{} exists and is not a folder", dir));
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create the folder: {}", dir, ec.message()));
  return fs::path(dir);
}

void write_text_file(const std::string& path, const std::string& text) {
  io::AtomicFile file(path);
  file.write(text);
  file.commit();
}

}  // namespace rectatlas::cli
