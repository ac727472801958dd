#pragma once
// The inputs of `rectatlas batch`: collecting mesh files from the command line, naming their
// output folders and hashing their bytes (the resume check, batch_manifest.h).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rectatlas::cli {

//! One mesh file of a batch.
struct BatchInput {
  std::filesystem::path path;  //!< absolute and lexically normal (symbolic links kept)
  std::string output;          //!< its folder's name under the batch's output folder
  std::uintmax_t size = 0;     //!< bytes (0 when it cannot be read)
  std::string hash;            //!< fnv1a64_file() ("" when it cannot be read)
};

//! Whether `path` names a mesh file by its extension (.obj, .ply, .off, .stl, any case).
bool is_mesh_file(const std::filesystem::path& path);

//! The mesh files that `args` name, in order: a mesh file as it is (even when it does not exist:
//! its failure is its own record), a folder's mesh files found recursively and sorted by path, a
//! .txt or .lst file's lines (blank and '#' lines skipped, relative paths taken from the list's
//! folder; a line may name a mesh file or a folder). A file named twice (the same absolute,
//! normal path) is kept once, where it came first. \throws UsageError for an argument that is
//! none of these or a list that cannot be read, and when no mesh file is found.
std::vector<std::filesystem::path> collect_inputs(const std::vector<std::string>& args);

//! The output folder names for `paths`, in order: each file's stem, the second and later with
//! that name (or a name already taken, or one of the batch's own files: manifest.jsonl,
//! summary.json, .parts) getting `-2`, `-3`, … in input order.
std::vector<std::string> output_names(const std::vector<std::filesystem::path>& paths);

//! "fnv1a64:" and 16 hex digits of FNV-1a (64 bits) of the file's bytes, and its size; it tells a
//! changed file from an unchanged one, it is not a cryptographic hash. Returns false when the file
//! cannot be read (hash and size then empty and 0).
bool hash_file(const std::filesystem::path& path, std::string& hash, std::uintmax_t& size);

//! \throws UsageError when `name` cannot be an output folder's name (empty, ".", "..", with a '/').
void check_output_name(const std::string& name);

}  // namespace rectatlas::cli
