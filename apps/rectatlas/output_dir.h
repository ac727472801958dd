#pragma once
// Output folders and small text outputs of the CLI.

#include <rectatlas/mesh.h>

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace rectatlas::cli {

//! Creates `dir` (and parents) if needed and returns it. \throws UsageError when it names the
//! input file itself or an existing non-folder.
std::filesystem::path prepare_output_dir(const std::string& dir, const std::string& input);

//! Writes text through a temporary file renamed over `path`.
void write_text_file(const std::string& path, const std::string& text);

//! Writes `mesh` as OBJ with the faces of chart k under `g chart_k` and vt = corner_uv[f][j]
//! for vertices(f)[j] (face_chart and corner_uv per face; charts names the count).
void write_charts_obj(const std::string& path, const Mesh& mesh,
                      const std::vector<Index>& face_chart, std::size_t charts,
                      const std::vector<std::array<Eigen::Vector2d, 3>>& corner_uv,
                      const std::string& header_comment);

}  // namespace rectatlas::cli
