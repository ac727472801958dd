// PLY writer: double coordinates and uint32 triangle lists, so that reading the file back gives
// the positions bit for bit (binary, or ASCII with 17 significant digits).

#include <fmt/format.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include <rectatlas/io/atomic_file.h>

namespace rectatlas::io {
namespace {

template <class T>
void append_le(std::string& out, T value) {
  auto bits =
      std::bit_cast<std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>>(value);
  if constexpr (std::endian::native == std::endian::big) {
    if constexpr (sizeof(T) == 8) {
      bits = __builtin_bswap64(bits);
    } else {
      bits = __builtin_bswap32(bits);
    }
  }
  char bytes[sizeof(bits)];
  std::memcpy(bytes, &bits, sizeof(bits));
  out.append(bytes, sizeof(bits));
}

}  // namespace

void write_ply(const std::string& path, const Mesh& mesh, const PlyWriteOptions& options) {
  const std::vector<Eigen::Vector3d>& positions = mesh.positions();
  std::string out = fmt::format(
      "ply\nformat {} 1.0\ncomment written by rectatlas\nelement vertex {}\n"
      "property double x\nproperty double y\nproperty double z\nelement face {}\n"
      "property list uchar uint vertex_indices\nend_header\n",
      options.binary ? "binary_little_endian" : "ascii", positions.size(), mesh.num_faces());
  if (options.binary) {
    // Built in memory and written once: 24 bytes a vertex and 13 a face.
    out.reserve(out.size() + 24 * positions.size() + 13 * mesh.num_faces());
    for (const Eigen::Vector3d& p : positions)
      for (int axis = 0; axis < 3; ++axis) append_le(out, p[axis]);
    for (const Face f : mesh.faces()) {
      out.push_back(3);
      for (const Vertex v : mesh.vertices(f)) append_le(out, static_cast<std::uint32_t>(v.idx()));
    }
  } else {
    auto it = std::back_inserter(out);
    for (const Eigen::Vector3d& p : positions)
      fmt::format_to(it, "{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
    for (const Face f : mesh.faces()) {
      const auto v = mesh.vertices(f);
      fmt::format_to(it, "3 {} {} {}\n", v[0].idx(), v[1].idx(), v[2].idx());
    }
  }
  AtomicFile file(path);
  file.write(out);
  file.commit();
}

}  // namespace rectatlas::io
