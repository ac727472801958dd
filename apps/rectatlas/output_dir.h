#pragma once
// Output folders and small text outputs of the CLI.

#include <rectatlas/mesh.h>

#include <CLI/CLI.hpp>

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace rectatlas::cli {

//! An output folder that is never silently mixed with an earlier run's files. A run writes into
//! a hidden working folder inside it (path()); finish() moves its files into place, removes the
//! files that rectatlas writes (the names listed in output_dir.cpp) but this run did not, and
//! names other files on stderr. A run that fails before finish() leaves the folder as it was.
class OutputDir {
 public:
  //! Checks `dir` without creating it. \throws UsageError when it names the input file or an
  //! existing non-folder, when it is not empty and `overwrite` is false, or when the input is
  //! one of the files a run would replace there.
  OutputDir(const std::string& dir, const std::string& input, bool overwrite);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  //! The working folder to write into, created (with `dir`) on the first call.
  const std::filesystem::path& path();
  //! The output folder itself, for messages.
  const std::filesystem::path& folder() const { return path_; }
  //! Moves this run's files into `dir` (see the class comment).
  void finish();

 private:
  std::filesystem::path path_;
  std::filesystem::path stage_;
};

//! Adds --overwrite, which lets a command write into a non-empty output folder (OutputDir).
void add_overwrite_flag(CLI::App& cmd, bool& overwrite);

//! Writes text through a temporary file renamed over `path`.
void write_text_file(const std::string& path, const std::string& text);

//! Writes `mesh` as OBJ with the faces of chart k under `g chart_k` and vt = corner_uv[f][j]
//! for vertices(f)[j] (face_chart and corner_uv per face; charts names the count).
void write_charts_obj(const std::string& path, const Mesh& mesh,
                      const std::vector<Index>& face_chart, std::size_t charts,
                      const std::vector<std::array<Eigen::Vector2d, 3>>& corner_uv,
                      const std::string& header_comment);

}  // namespace rectatlas::cli
