#include <rectatlas/io/write.h>
#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include <rectatlas/io/atomic_file.h>

namespace rectatlas::io {
namespace {

// fmt's "{}" prints the shortest decimal that parses back to the same double.
void append_vector(fmt::memory_buffer& buf, const char* key, const double* p, int n) {
  fmt::format_to(std::back_inserter(buf), "{}", key);
  for (int i = 0; i < n; ++i) fmt::format_to(std::back_inserter(buf), " {}", p[i]);
  buf.push_back('\n');
}

// Text built in a buffer and written to the temporary file a megabyte at a time.
struct BufferedFile {
  AtomicFile file;
  fmt::memory_buffer buf;
  explicit BufferedFile(const std::string& path) : file(path) {}
  void flush_if_large() {
    if (buf.size() > (1U << 20)) {
      file.write(buf.data(), buf.size());
      buf.clear();
    }
  }
  void commit() {
    file.write(buf.data(), buf.size());
    file.commit();
  }
};

}  // namespace

void write_obj(const std::string& path, const Mesh& mesh, const ObjWriteOptions& options) {
  BufferedFile out(path);
  fmt::memory_buffer& buf = out.buf;
  const auto flush_if_large = [&] { out.flush_if_large(); };
  if (!options.header_comment.empty()) {
    std::size_t begin = 0;
    while (begin <= options.header_comment.size()) {
      const std::size_t end =
          std::min(options.header_comment.find('\n', begin), options.header_comment.size());
      fmt::format_to(std::back_inserter(buf), "# {}\n",
                     std::string_view(options.header_comment).substr(begin, end - begin));
      begin = end + 1;
    }
  }
  for (Vertex v : mesh.vertices()) {
    append_vector(buf, "v", mesh.position(v).data(), 3);
    flush_if_large();
  }

  // One `vt` per distinct UV and group at each vertex, numbered in order of first use: two
  // groups never share a vt, even where their UVs coincide (one texture per chart).
  std::vector<Index> corner_vt;
  if (options.corner_uv != nullptr) {
    const auto& uv = *options.corner_uv;
    const auto group_of = [&](Face f) {
      return options.face_group != nullptr ? (*options.face_group)[f] : 0U;
    };
    corner_vt.assign(mesh.num_halfedges(), 0);
    std::vector<std::vector<Index>> vertex_vts(mesh.num_vertices());
    std::vector<const Eigen::Vector2d*> vt_values;
    std::vector<std::uint32_t> vt_group;
    for (Face f : mesh.faces()) {
      const std::uint32_t g = group_of(f);
      for (Halfedge h : mesh.halfedges(f)) {
        auto& list = vertex_vts[mesh.to_vertex(h).idx()];
        const auto same = std::find_if(list.begin(), list.end(), [&](Index i) {
          return vt_group[i] == g && *vt_values[i] == uv[h];
        });
        if (same != list.end()) {
          corner_vt[h.idx()] = *same;
          continue;
        }
        const auto index = static_cast<Index>(vt_values.size());
        vt_values.push_back(&uv[h]);
        vt_group.push_back(g);
        list.push_back(index);
        corner_vt[h.idx()] = index;
        append_vector(buf, "vt", uv[h].data(), 2);
        flush_if_large();
      }
    }
  }

  std::vector<Index> order(mesh.num_faces());
  std::iota(order.begin(), order.end(), Index{0});
  if (options.face_group != nullptr) {
    const auto& group = *options.face_group;
    std::stable_sort(order.begin(), order.end(),
                     [&](Index a, Index b) { return group[Face(a)] < group[Face(b)]; });
  }
  bool first = true;
  std::uint32_t current = 0;
  for (Index fi : order) {
    const Face f(fi);
    if (options.face_group != nullptr && (first || (*options.face_group)[f] != current)) {
      current = (*options.face_group)[f];
      if (current < options.group_names.size())
        fmt::format_to(std::back_inserter(buf), "g {}\n", options.group_names[current]);
      else
        fmt::format_to(std::back_inserter(buf), "g group_{}\n", current);
    }
    first = false;
    buf.push_back('f');
    const auto hs = mesh.halfedges(f);
    // halfedges(f) point to corners 1, 2, 0 of vertices(f); write in vertices(f) order.
    for (int k = 0; k < 3; ++k) {
      const Halfedge h = hs[(k + 2) % 3];
      if (corner_vt.empty())
        fmt::format_to(std::back_inserter(buf), " {}", mesh.to_vertex(h).idx() + 1);
      else
        fmt::format_to(std::back_inserter(buf), " {}/{}", mesh.to_vertex(h).idx() + 1,
                       corner_vt[h.idx()] + 1);
    }
    buf.push_back('\n');
    flush_if_large();
  }
  out.commit();
}

void write_obj(const std::string& path, const PolygonMesh& mesh, const std::string& header,
               std::span<const Eigen::Vector3d> normals) {
  if (!normals.empty() && normals.size() != mesh.num_vertices())
    throw UsageError(
        fmt::format("write_obj: {} normals for {} vertices", normals.size(), mesh.num_vertices()));
  BufferedFile out(path);
  fmt::memory_buffer& buf = out.buf;
  const auto flush_if_large = [&] { out.flush_if_large(); };
  if (!header.empty()) fmt::format_to(std::back_inserter(buf), "# {}\n", header);
  for (const Eigen::Vector3d& p : mesh.positions) {
    fmt::format_to(std::back_inserter(buf), "v {} {} {}\n", p.x(), p.y(), p.z());
    flush_if_large();
  }
  for (const Eigen::Vector3d& n : normals) {
    fmt::format_to(std::back_inserter(buf), "vn {} {} {}\n", n.x(), n.y(), n.z());
    flush_if_large();
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    buf.push_back('f');
    for (const std::uint32_t v : mesh.face(f)) {
      if (normals.empty())
        fmt::format_to(std::back_inserter(buf), " {}", v + 1);
      else
        fmt::format_to(std::back_inserter(buf), " {}//{}", v + 1, v + 1);
    }
    buf.push_back('\n');
    flush_if_large();
  }
  out.commit();
}

}  // namespace rectatlas::io
