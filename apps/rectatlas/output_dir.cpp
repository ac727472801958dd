#include "output_dir.h"

#include <rectatlas/error.h>
#include <rectatlas/io.h>
#include <rectatlas/shapes.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

#include <stdlib.h>

#include "io/file.h"

namespace rectatlas::cli {

namespace {

namespace fs = std::filesystem;

// Every file name a rectatlas command writes into its output folder.
bool is_output_name(const std::string& name) {
  static constexpr const char* kNames[] = {
      "clusters.obj", "clusters.json", "charts.png", "mesh.obj",      "atlas.json", "atlas.png",
      "stretch.png",  "preview.png",   "mesh.glb",   "positions.exr", "normals.exr"};
  for (const char* n : kNames)
    if (name == n) return true;
  // `demo` writes its built-in shape as SHAPE.obj.
  return name.ends_with(".obj") && shapes::shape_from_name(name.substr(0, name.size() - 4));
}

}  // namespace

OutputDir::OutputDir(const std::string& dir, const std::string& input, bool overwrite)
    : path_(dir) {
  std::error_code ec;
  if (!input.empty() && fs::exists(dir, ec) && fs::equivalent(dir, input, ec))
    throw UsageError(fmt::format("the output folder {} is the input file", dir));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError(fmt::format("{} exists and is not a folder", dir));
  if (!fs::is_directory(dir, ec)) return;
  fs::directory_iterator it(dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot list the folder: {}", dir, ec.message()));
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!overwrite)
      throw UsageError(
          fmt::format("the output folder {} is not empty (it holds {}); pass "
                      "--overwrite to replace rectatlas's files there",
                      dir, name));
    // Replacing the outputs there would replace (or remove) the input itself.
    if (!input.empty() && is_output_name(name) && fs::equivalent(it->path(), input, ec))
      throw UsageError(
          fmt::format("the input {} is one of the files rectatlas writes in {}; "
                      "choose another output folder",
                      input, dir));
  }
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!stage_.empty()) fs::remove_all(stage_, ec);
}

const fs::path& OutputDir::path() {
  if (!stage_.empty()) return stage_;
  std::error_code ec;
  fs::create_directories(path_, ec);
  if (ec)
    throw Error(fmt::format("{}: cannot create the folder: {}", path_.string(), ec.message()));
  // A hidden folder inside the output folder: renames from it stay on one filesystem.
  std::string pattern = (path_ / ".rectatlas-run-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw Error(fmt::format("{}: cannot create a working folder: {}", path_.string(),
                            std::strerror(errno)));
  stage_ = pattern;
  return stage_;
}

void OutputDir::finish() {
  std::error_code ec;
  std::vector<std::string> written, foreign;
  for (const fs::directory_entry& e : fs::directory_iterator(path(), ec))
    written.push_back(e.path().filename().string());
  std::vector<fs::path> stale;
  for (const fs::directory_entry& e : fs::directory_iterator(path_, ec)) {
    const std::string name = e.path().filename().string();
    if (name == stage_.filename().string()) continue;
    // A working folder left by a run that was killed is never anyone else's.
    if (std::string_view(name).starts_with(".rectatlas-run-") ||
        (is_output_name(name) && std::find(written.begin(), written.end(), name) == written.end()))
      stale.push_back(e.path());
    else if (!is_output_name(name))
      foreign.push_back(name);
  }
  for (const fs::path& p : stale) {
    std::error_code remove_ec;
    fs::remove_all(p, remove_ec);
  }
  for (const std::string& name : written) {
    fs::rename(stage_ / name, path_ / name, ec);
    if (ec)
      throw Error(
          fmt::format("{}: cannot move {} into place: {}", path_.string(), name, ec.message()));
  }
  fs::remove_all(stage_, ec);
  stage_.clear();
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    std::string list;
    for (const std::string& n : foreign) list += (list.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "rectatlas: note: %s also holds files rectatlas did not write: %s\n",
                 path_.string().c_str(), list.c_str());
  }
}

void add_overwrite_flag(CLI::App& cmd, bool& overwrite) {
  cmd.add_flag("--overwrite", overwrite,
               "Write into a non-empty output folder: rectatlas's files there are replaced, and "
               "those this run does not write are removed");
}

void write_text_file(const std::string& path, const std::string& text) {
  io::AtomicFile file(path);
  file.write(text);
  file.commit();
}

void write_charts_obj(const std::string& path, const Mesh& mesh,
                      const std::vector<Index>& face_chart, std::size_t charts,
                      const std::vector<std::array<Eigen::Vector2d, 3>>& corner_uv,
                      const std::string& header_comment) {
  Mesh out = mesh;
  auto uv = out.add_halfedge_attribute<Eigen::Vector2d>(Eigen::Vector2d::Zero());
  auto group = out.add_face_attribute<std::uint32_t>(0);
  for (Face f : out.faces()) {
    group[f] = face_chart[f.idx()];
    const auto hs = out.halfedges(f);  // towards corners 1, 2, 0
    for (int k = 0; k < 3; ++k) uv[hs[(k + 2) % 3]] = corner_uv[f.idx()][k];
  }
  io::ObjWriteOptions write;
  write.corner_uv = &uv;
  write.face_group = &group;
  write.group_names.resize(charts);
  for (std::size_t k = 0; k < charts; ++k) write.group_names[k] = fmt::format("chart_{}", k);
  write.header_comment = header_comment;
  io::write_obj(path, out, write);
}

}  // namespace rectatlas::cli
