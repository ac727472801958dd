// PLY writer: double coordinates and uint32 triangle lists, so that reading the file back gives
// the positions bit for bit (binary, or ASCII with 17 significant digits).

#include <fmt/format.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <span>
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

// Faces as face_start/face_vertices rows; the count of a row is a uchar where every face has at
// most 255 vertices (what most readers expect), a uint otherwise.
void write_ply_rows(const std::string& path, const std::vector<Eigen::Vector3d>& positions,
                    std::span<const std::uint32_t> face_start,
                    std::span<const std::uint32_t> face_vertices, const PlyWriteOptions& options) {
  const std::size_t faces = face_start.size() - 1;
  std::uint32_t largest = 0;
  for (std::size_t f = 0; f < faces; ++f)
    largest = std::max(largest, face_start[f + 1] - face_start[f]);
  const bool small = largest <= 255;
  std::string out = fmt::format(
      "ply\nformat {} 1.0\ncomment written by rectatlas\nelement vertex {}\n"
      "property double x\nproperty double y\nproperty double z\nelement face {}\n"
      "property list {} uint vertex_indices\nend_header\n",
      options.binary ? "binary_little_endian" : "ascii", positions.size(), faces,
      small ? "uchar" : "uint");
  if (options.binary) {
    // Built in memory and written once: 24 bytes a vertex, 1 (or 4) and 4 a corner a face.
    out.reserve(out.size() + 24 * positions.size() + (small ? 1 : 4) * faces +
                4 * face_vertices.size());
    for (const Eigen::Vector3d& p : positions)
      for (int axis = 0; axis < 3; ++axis) append_le(out, p[axis]);
    for (std::size_t f = 0; f < faces; ++f) {
      const std::uint32_t count = face_start[f + 1] - face_start[f];
      if (small)
        out.push_back(static_cast<char>(count));
      else
        append_le(out, count);
      for (std::uint32_t c = face_start[f]; c < face_start[f + 1]; ++c)
        append_le(out, face_vertices[c]);
    }
  } else {
    auto it = std::back_inserter(out);
    for (const Eigen::Vector3d& p : positions)
      fmt::format_to(it, "{:.17g} {:.17g} {:.17g}\n", p.x(), p.y(), p.z());
    for (std::size_t f = 0; f < faces; ++f) {
      fmt::format_to(it, "{}", face_start[f + 1] - face_start[f]);
      for (std::uint32_t c = face_start[f]; c < face_start[f + 1]; ++c)
        fmt::format_to(it, " {}", face_vertices[c]);
      out.push_back('\n');
    }
  }
  AtomicFile file(path);
  file.write(out);
  file.commit();
}

}  // namespace

void write_ply(const std::string& path, const Mesh& mesh, const PlyWriteOptions& options) {
  std::vector<std::uint32_t> start(mesh.num_faces() + 1), corners;
  corners.reserve(3 * mesh.num_faces());
  for (const Face f : mesh.faces()) {
    for (const Vertex v : mesh.vertices(f)) corners.push_back(static_cast<std::uint32_t>(v.idx()));
    start[f.idx() + 1] = static_cast<std::uint32_t>(corners.size());
  }
  write_ply_rows(path, mesh.positions(), start, corners, options);
}

void write_ply(const std::string& path, const PolygonMesh& mesh, const PlyWriteOptions& options) {
  write_ply_rows(path, mesh.positions, mesh.face_start, mesh.face_vertices, options);
}

}  // namespace rectatlas::io
