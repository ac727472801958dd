// Write → read round trips: positions must come back bit for bit and faces exactly, for binary
// PLY, ASCII PLY and OBJ.

#include <gtest/gtest.h>
#include <rectatlas/io/read.h>
#include <rectatlas/io/write.h>
#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/repair.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace rectatlas {
namespace {

// A grid of n x n quads split into triangles, with positions drawn over many orders of
// magnitude (and a few awkward values) so that any printing or parsing loss shows.
Mesh awkward_grid(int n) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::vector<Eigen::Vector3d> positions;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      positions.emplace_back(i + unit(rng) * 0.1, j + 1.0 / 3.0,
                             unit(rng) * std::pow(10.0, exponent(rng)));
  positions[0] = Eigen::Vector3d(0.1, 5e-324, 1.7976931348623157e308);
  positions[1] = Eigen::Vector3d(0.30000000000000004, -2.2250738585072014e-308, 1e-310);
  std::vector<std::array<Index, 3>> triangles;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<Index>(j * (n + 1) + i);
      const Index b = a + 1, c = a + static_cast<Index>(n) + 2, d = a + static_cast<Index>(n) + 1;
      triangles.push_back({a, b, c});
      triangles.push_back({a, c, d});
    }
  return Mesh::from_triangles(std::move(positions), triangles);
}

std::string temp_path(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "rectatlas_rt";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void expect_same(const Mesh& mesh, const PolygonSoup& soup) {
  ASSERT_EQ(soup.positions.size(), mesh.num_vertices());
  for (std::size_t v = 0; v < soup.positions.size(); ++v)
    for (int axis = 0; axis < 3; ++axis)
      ASSERT_TRUE(same_bits(soup.positions[v][axis], mesh.positions()[v][axis]))
          << "vertex " << v << " axis " << axis << ": read " << soup.positions[v][axis]
          << ", wrote " << mesh.positions()[v][axis];
  ASSERT_EQ(soup.num_faces(), mesh.num_faces());
  for (const Face f : mesh.faces()) {
    ASSERT_EQ(soup.face_size(f.idx()), 3U) << "face " << f.idx();
    const auto v = mesh.vertices(f);
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(soup.face_vertices[soup.face_start[f.idx()] + c], v[c].idx())
          << "face " << f.idx() << " corner " << c;
  }
}

TEST(RoundTrip, PlyBinary) {
  const Mesh mesh = awkward_grid(12);
  const std::string path = temp_path("grid.ply");
  io::write_ply(path, mesh);
  expect_same(mesh, io::read_soup(path));
}

TEST(RoundTrip, PlyAscii) {
  const Mesh mesh = awkward_grid(12);
  const std::string path = temp_path("grid_ascii.ply");
  io::write_ply(path, mesh, {.binary = false});
  EXPECT_EQ(io::read_file_bytes(path).find("format ascii 1.0"), 4U);
  expect_same(mesh, io::read_soup(path));
}

TEST(RoundTrip, PlyKeepsNegativeZero) {
  const std::array<Index, 3> tri[] = {{0, 1, 2}};
  const Mesh mesh = Mesh::from_triangles({{-0.0, 0, 0}, {1, -0.0, 0}, {0, 1, -0.0}}, tri);
  for (const bool binary : {true, false}) {
    const std::string path = temp_path(binary ? "zero.ply" : "zero_ascii.ply");
    io::write_ply(path, mesh, {.binary = binary});
    expect_same(mesh, io::read_soup(path));
  }
}

TEST(RoundTrip, Obj) {
  const Mesh mesh = awkward_grid(12);
  const std::string path = temp_path("grid.obj");
  io::write_obj(path, mesh);
  expect_same(mesh, io::read_soup(path));
}

TEST(RoundTrip, RepairedPolygonSoupThroughAllWriters) {
  // Quads and a pentagon, repaired (triangulated) first, then written and read back.
  PolygonSoup soup;
  soup.positions = {{0, 0, 0},    {1, 0, 0}, {2, 0, 0},         {0, 1, 0},
                    {1, 1, 0.25}, {2, 1, 0}, {1, 2, 1.0 / 7.0}, {0, 2, 0}};
  const std::uint32_t q0[] = {0, 1, 4, 3}, q1[] = {1, 2, 5, 4}, p[] = {3, 4, 5, 6, 7};
  soup.add_face(q0, 4);
  soup.add_face(q1, 4);
  soup.add_face(p, 5);
  const Mesh mesh = mesh::repair(soup).mesh;
  ASSERT_GT(mesh.num_faces(), 3U);
  const std::string ply = temp_path("repaired.ply"), ascii = temp_path("repaired_ascii.ply"),
                    obj = temp_path("repaired.obj");
  io::write_ply(ply, mesh);
  io::write_ply(ascii, mesh, {.binary = false});
  io::write_obj(obj, mesh);
  expect_same(mesh, io::read_soup(ply));
  expect_same(mesh, io::read_soup(ascii));
  expect_same(mesh, io::read_soup(obj));
}

TEST(RoundTrip, WritePlyReplacesAtomically) {
  const Mesh mesh = awkward_grid(2);
  const std::string path = temp_path("replace.ply");
  io::write_ply(path, awkward_grid(5));
  io::write_ply(path, mesh);
  expect_same(mesh, io::read_soup(path));
  // No temporary files are left beside it.
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace rectatlas
