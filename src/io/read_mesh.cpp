#include <rectatlas/io/read.h>

namespace rectatlas::io {

mesh::RepairResult read_mesh(const std::string& path, const ReadOptions& read,
                             mesh::RepairOptions repair) {
  const PolygonSoup soup = read_soup(path, read);
  repair.source = path;
  return mesh::repair(soup, repair);
}

}  // namespace rectatlas::io
