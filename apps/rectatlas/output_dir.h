#pragma once
// Output folders and small text outputs of the CLI.

#include <rectatlas/mesh/mesh.h>

#include <CLI/CLI.hpp>

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "folder_lock.h"

namespace rectatlas::cli {

//! An output folder that is never silently mixed with an earlier run's files, nor written by two
//! runs at once. A run holds the folder's lock (FolderLock) from its start to its end and writes
//! into a hidden working folder inside it (path()); finish() swaps its files in for rectatlas's
//! files there (the names listed in output_dir.cpp), removing those this run did not write, and
//! names the other files on stderr. A run that fails before finish() leaves the folder as it was
//! (and removes it if the run made it); one killed at any point leaves hidden folders that the
//! next run, holding the lock, cleans up, finishing or undoing an interrupted swap first, so that
//! the folder then holds the whole earlier set of outputs or the whole new one.
class OutputDir {
 public:
  //! Makes `dir` if needed, takes its lock, recovers what a killed run left and makes the
  //! working folder, all before the run computes anything. \throws UsageError when `dir` is
  //! empty, names the input file or an existing non-folder, cannot be made or written, is being
  //! written by another run, is not empty and `overwrite` is false, or when the input is one of
  //! the files a run would replace there.
  OutputDir(const std::string& dir, const std::string& input, bool overwrite);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  //! The working folder to write into.
  const std::filesystem::path& path() const { return stage_; }
  //! The output folder itself, for messages.
  const std::filesystem::path& folder() const { return path_; }
  //! Moves this run's files into `dir` (see the class comment) and lets go of the lock.
  void finish();

 private:
  //! The folders made for `dir`, deepest first: removed again, when empty, after a failed run.
  struct MadeFolders {
    std::vector<std::filesystem::path> paths;
    MadeFolders() = default;
    MadeFolders(const MadeFolders&) = delete;
    MadeFolders& operator=(const MadeFolders&) = delete;
    ~MadeFolders();
  };

  // Declared in the order they are needed: the lock goes before the folders it sits in.
  std::filesystem::path path_;
  MadeFolders made_;
  std::optional<FolderLock> lock_;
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
