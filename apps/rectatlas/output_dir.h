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

//! An output folder that is never silently mixed with an earlier run's files.
class OutputDir {
 public:
  //! Creates `dir` (and parents) if needed. \throws UsageError when it names the input file or
  //! an existing non-folder, or when it is not empty and `overwrite` is false.
  OutputDir(const std::string& dir, const std::string& input, bool overwrite);
  const std::filesystem::path& path() const { return path_; }
  //! Removes the files that rectatlas writes (kOutputNames) but this run did not rewrite, so
  //! that the folder holds one run's outputs; other files stay, and are named on stderr.
  void finish() const;

 private:
  std::filesystem::path path_;
  std::filesystem::file_time_type start_;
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
