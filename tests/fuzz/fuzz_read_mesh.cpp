// libFuzzer target for io::read_mesh, the library's whole way in: the file on disk, the format by
// extension or by content, the reader, and mesh::repair under the options the CLI can set. The
// input's last byte picks the extension and the options (so a real file plus one byte is a
// seed); the bytes before it are the file.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/repair.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace {

// A folder of this process's own, made once and removed at exit: the file is rewritten for
// every input, under the name whose extension the input asks for.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "rectatlas-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    return std::filesystem::path(pattern);
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t choice = data[size - 1];
  static constexpr const char* kNames[] = {"mesh",     "mesh.obj", "mesh.ply", "mesh.off",
                                           "mesh.stl", "mesh.OBJ", "mesh.Ply", "mesh.txt"};
  const std::string path = (scratch() / kNames[(choice >> 4U) & 7U]).string();
  // A new file each time: truncating one that has data makes ext4 write it out on close
  // (auto_da_alloc), which is most of a run's time.
  std::remove(path.c_str());
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 1 && std::fwrite(data, 1, size - 1, file) != size - 1) std::abort();
  if (std::fclose(file) != 0) std::abort();

  rectatlas::mesh::RepairOptions options;
  options.strict = (choice & 1U) != 0;
  options.weld_vertices = (choice & 2U) != 0;
  static constexpr double kTolerances[] = {0.0, 1e-9, 1e-4, 0.1};
  options.weld_tolerance = kTolerances[(choice >> 2U) & 3U];
  try {
    const rectatlas::mesh::RepairResult result = rectatlas::io::read_mesh(path, {}, options);
    // A repaired mesh is a valid half-edge mesh: anything else is a finding.
    if (!result.mesh.check_invariants().empty()) std::abort();
  } catch (const rectatlas::Error&) {
    // Rejecting bad input with a message is the expected outcome.
  }
  return 0;
}
