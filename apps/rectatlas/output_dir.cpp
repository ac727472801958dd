#include "output_dir.h"

#include <rectatlas/error.h>
#include <rectatlas/io.h>

#include <fmt/format.h>

#include "io/file.h"

namespace rectatlas::cli {

std::filesystem::path prepare_output_dir(const std::string& dir, const std::string& input) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!input.empty() && fs::exists(dir, ec) && fs::equivalent(dir, input, ec))
    throw UsageError(fmt::format("the output folder {} is the input file", dir));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError(fmt::format("{} exists and is not a folder", dir));
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create the folder: {}", dir, ec.message()));
  return fs::path(dir);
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
