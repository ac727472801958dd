#pragma once
// Output folders and small text outputs of the CLI.

#include <filesystem>
#include <string>

namespace rectatlas::cli {

//! Creates `dir` (and parents) if needed and returns it. \throws UsageError when it names the
//! input file itself or an existing non-folder.
std::filesystem::path prepare_output_dir(const std::string& dir, const std::string& input);

//! Writes text through a temporary file renamed over `path`.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace rectatlas::cli
