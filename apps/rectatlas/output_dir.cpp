#include "output_dir.h"

#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/shapes.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include <stdlib.h>

#include <rectatlas/io/atomic_file.h>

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
  // The pde commands: `reaction-diffusion`, `geodesics`, `smooth`, `quad-mesh`, and the
  // report.json of each.
  static constexpr const char* kPde[] = {
      "pattern.png",    "pattern.exr",    "distance.ply",   "distance.exr",
      "isolines.png",   "path.obj",       "smoothed.obj",   "quads.obj",
      "quads.ply",      "subdivided.obj", "subdivided.png", "geometry_image.exr",
      "animation.webp", "dye.exr",        "velocity.exr",   "report.json"};
  for (const char* n : kPde)
    if (name == n) return true;
  // `fluid` writes frame_000.png, frame_001.png, …
  if (name.size() == 13 && name.starts_with("frame_") && name.ends_with(".png") &&
      std::all_of(name.begin() + 6, name.begin() + 9, [](char c) { return c >= '0' && c <= '9'; }))
    return true;
  // `demo` writes its built-in shape as SHAPE.obj.
  return name.ends_with(".obj") && shapes::shape_from_name(name.substr(0, name.size() - 4));
}

// The hidden folders of one run, all with the suffix mkdtemp gave its working folder: the
// working folder while it is written, renamed to the new set once the earlier outputs are in
// the folder of the old set. That rename is the swap's commit point.
constexpr std::string_view kRunPrefix = ".rectatlas-run-";
constexpr std::string_view kNewPrefix = ".rectatlas-new-";
constexpr std::string_view kOldPrefix = ".rectatlas-old-";

fs::path hidden(const fs::path& dir, std::string_view prefix, std::string_view id) {
  return dir / (std::string(prefix) + std::string(id));
}

// Renames every entry of `from` into `to`; what cannot be moved stays for the next try.
void move_entries(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(from, ec)) {
    std::error_code rename_ec;
    fs::rename(e.path(), to / e.path().filename(), rename_ec);
  }
}

// Completes a swap that reached its commit point, undoes one that did not, and removes the
// working folders of runs that were killed. Only a holder of the folder's lock calls it, so no
// hidden folder found is in use. Each step is safe to repeat when this is interrupted in turn.
void recover(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (std::string name = e.path().filename().string(); name.starts_with(".rectatlas-"))
      names.push_back(std::move(name));
  std::sort(names.begin(), names.end());
  const auto each = [&](std::string_view prefix, auto&& fn) {
    for (const std::string& name : names)
      if (name.starts_with(prefix) && fs::exists(dir / name, ec))
        fn(std::string_view(name).substr(prefix.size()));
  };
  each(kNewPrefix, [&](std::string_view id) {
    move_entries(hidden(dir, kNewPrefix, id), dir);
    fs::remove_all(hidden(dir, kOldPrefix, id), ec);
    fs::remove(hidden(dir, kNewPrefix, id), ec);
  });
  each(kOldPrefix, [&](std::string_view id) {
    move_entries(hidden(dir, kOldPrefix, id), dir);
    fs::remove_all(hidden(dir, kRunPrefix, id), ec);
    fs::remove(hidden(dir, kOldPrefix, id), ec);
  });
  each(kRunPrefix, [&](std::string_view id) { fs::remove_all(hidden(dir, kRunPrefix, id), ec); });
}

// RECTATLAS_TEST_KILL_AFTER_RENAMES=K kills the process (SIGKILL) right after the swap's K-th
// rename, so that tests/test_output_dir.cpp can interrupt it at every step; unset, it does
// nothing.
class SwapSteps {
 public:
  SwapSteps() {
    if (const char* k = std::getenv("RECTATLAS_TEST_KILL_AFTER_RENAMES")) left_ = std::atoi(k);
  }
  void renamed() {
    if (left_ > 0 && --left_ == 0) std::raise(SIGKILL);
  }

 private:
  int left_ = 0;
};

}  // namespace

OutputDir::MadeFolders::~MadeFolders() {
  std::error_code ec;
  for (const fs::path& p : paths) fs::remove(p, ec);  // only if empty
}

OutputDir::OutputDir(const std::string& dir, const std::string& input, bool overwrite)
    : path_(dir) {
  if (dir.empty()) throw UsageError("the output folder is an empty name; give -o a folder");
  std::error_code ec;
  if (!input.empty() && fs::exists(dir, ec) && fs::equivalent(dir, input, ec))
    throw UsageError(fmt::format("the output folder {} is the input file", dir));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError(fmt::format("{} exists and is not a folder", dir));
  for (fs::path p = path_; !p.empty() && p != p.parent_path() && !fs::exists(p, ec);
       p = p.parent_path())
    made_.paths.push_back(p);
  fs::create_directories(path_, ec);
  if (ec)
    throw UsageError(fmt::format("cannot create the output folder {}: {}", dir, ec.message()));
  lock_.emplace(path_);
  recover(path_);

  fs::directory_iterator it(dir, ec);
  if (ec) throw UsageError(fmt::format("{}: cannot list the folder: {}", dir, ec.message()));
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name == FolderLock::kFileName) continue;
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
  // Inside the output folder, so that every rename of the swap stays on one filesystem.
  std::string pattern = (path_ / (std::string(kRunPrefix) + "XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw UsageError(
        fmt::format("cannot write in the output folder {}: {}", dir, std::strerror(errno)));
  stage_ = pattern;
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!stage_.empty()) fs::remove_all(stage_, ec);
}

void OutputDir::finish() {
  if (stage_.empty()) throw Error(fmt::format("{}: written twice", path_.string()));
  const std::string id = stage_.filename().string().substr(kRunPrefix.size());
  const fs::path aside = hidden(path_, kOldPrefix, id);
  const fs::path ready = hidden(path_, kNewPrefix, id);
  std::error_code ec;
  std::vector<std::string> written, earlier, foreign;
  for (const fs::directory_entry& e : fs::directory_iterator(stage_, ec))
    written.push_back(e.path().filename().string());
  for (const fs::directory_entry& e : fs::directory_iterator(path_, ec)) {
    const std::string name = e.path().filename().string();
    if (name == FolderLock::kFileName || e.path() == stage_) continue;
    (is_output_name(name) ? earlier : foreign).push_back(name);
  }
  // The earlier outputs go aside, the complete new set comes in, the earlier ones go: a run
  // killed in between leaves what recover() needs to get back to one whole set.
  SwapSteps steps;
  const auto move = [&](const fs::path& from, const fs::path& to) {
    fs::rename(from, to, ec);
    if (ec) {
      const std::string message = fmt::format("{}: cannot move {} into place: {}", path_.string(),
                                              from.filename().string(), ec.message());
      stage_.clear();
      recover(path_);
      throw Error(message);
    }
    steps.renamed();
  };
  if (!earlier.empty() && !fs::create_directory(aside, ec) && ec)
    throw Error(fmt::format("{}: cannot make a folder: {}", path_.string(), ec.message()));
  for (const std::string& name : earlier) move(path_ / name, aside / name);
  move(stage_, ready);
  for (const std::string& name : written) move(ready / name, path_ / name);
  stage_.clear();
  fs::remove_all(aside, ec);
  fs::remove(ready, ec);
  made_.paths.clear();
  lock_.reset();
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
