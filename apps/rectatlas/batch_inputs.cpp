#include "batch_inputs.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <set>
#include <system_error>
#include <unordered_set>

namespace rectatlas::cli {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_list_file(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  return ext == ".txt" || ext == ".lst";
}

// Symbolic links are kept as they are: two links to one mesh are two inputs (the benchmark's
// folder of links), while "a/../b.obj" and "b.obj" are one.
fs::path absolute_normal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

class Collector {
 public:
  void add(const fs::path& arg, int depth) {
    std::error_code ec;
    const fs::path path = absolute_normal(arg);
    if (fs::is_directory(path, ec)) {
      add_folder(path);
    } else if (is_list_file(path)) {
      add_list(path, depth);
    } else if (is_mesh_file(path)) {
      add_file(path);
    } else if (!fs::exists(path, ec)) {
      throw UsageError(fmt::format("{}: no such file or folder", arg.string()));
    } else {
      throw UsageError(fmt::format(
          "{}: not a mesh file (.obj, .ply, .off, .stl), a folder or a list (.txt, .lst)",
          arg.string()));
    }
  }
  std::vector<fs::path> take() { return std::move(files_); }

 private:
  void add_file(const fs::path& path) {
    if (seen_.insert(path.string()).second) files_.push_back(path);
  }

  void add_folder(const fs::path& folder) {
    std::vector<fs::path> found;
    std::error_code ec;
    fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
    if (ec) throw UsageError(fmt::format("{}: cannot list: {}", folder.string(), ec.message()));
    for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
      if (ec) break;
      std::error_code type_ec;
      if (is_mesh_file(it->path()) && !it->is_directory(type_ec)) found.push_back(it->path());
    }
    if (ec) throw UsageError(fmt::format("{}: cannot list: {}", folder.string(), ec.message()));
    std::sort(found.begin(), found.end());
    for (const fs::path& p : found) add_file(absolute_normal(p));
  }

  void add_list(const fs::path& list, int depth) {
    // A list naming itself, or two naming each other, would never end.
    if (depth > 8) throw UsageError(fmt::format("{}: lists nested too deep", list.string()));
    std::ifstream in(list);
    if (!in) throw UsageError(fmt::format("{}: cannot read the list", list.string()));
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line[first] == '#') continue;
      const auto last = line.find_last_not_of(" \t");
      const fs::path entry = line.substr(first, last - first + 1);
      add(entry.is_absolute() ? entry : list.parent_path() / entry, depth + 1);
    }
  }

  std::vector<fs::path> files_;
  std::unordered_set<std::string> seen_;
};

}  // namespace

bool is_mesh_file(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  return ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl";
}

std::vector<fs::path> collect_inputs(const std::vector<std::string>& args) {
  Collector collector;
  for (const std::string& a : args) collector.add(a, 0);
  std::vector<fs::path> files = collector.take();
  if (files.empty()) throw UsageError("no mesh file (.obj, .ply, .off, .stl) among the inputs");
  return files;
}

std::vector<std::string> output_names(const std::vector<fs::path>& paths) {
  std::vector<std::string> names;
  // The batch's own files beside the folders.
  std::set<std::string> taken = {"manifest.jsonl", "summary.json", ".parts"};
  for (const fs::path& p : paths) {
    const std::string stem = p.stem().string();
    std::string name = stem;
    for (int k = 2; !taken.insert(name).second; ++k) name = fmt::format("{}-{}", stem, k);
    names.push_back(name);
  }
  return names;
}

bool hash_file(const fs::path& path, std::string& hash, std::uintmax_t& size) {
  hash.clear();
  size = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::uint64_t h = 14695981039346656037ULL;
  std::vector<unsigned char> buffer(1 << 16);
  std::uintmax_t bytes = 0;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), f)) > 0) {
    bytes += n;
    for (std::size_t i = 0; i < n; ++i) {
      h ^= buffer[i];
      h *= 1099511628211ULL;
    }
  }
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  if (!ok) return false;
  hash = fmt::format("fnv1a64:{:016x}", h);
  size = bytes;
  return true;
}

void check_output_name(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
    throw UsageError(
        fmt::format("--name '{}': expected a folder name (not empty, '.', '..', no '/')", name));
}

}  // namespace rectatlas::cli
