#pragma once
// Tiny meshes and soups built in code for the tests, and their scratch folders.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/soup.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

// 1 in the ASan+UBSan build, where the slowest cases on the large shared meshes are skipped.
#if defined(__SANITIZE_ADDRESS__)
#define RECTATLAS_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RECTATLAS_TEST_ASAN 1
#endif
#endif
#ifndef RECTATLAS_TEST_ASAN
#define RECTATLAS_TEST_ASAN 0
#endif

namespace rectatlas::test {

//! Expects fn() to throw a UsageError whose message is exactly `message`.
template <class Fn>
void expect_usage_error(Fn&& fn, const std::string& message) {
  try {
    fn();
    ADD_FAILURE() << "no UsageError; expected: " << message;
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

//! A fresh, empty folder under the system temp folder, named after `name` and this process.
//! `p` in single quotes, for a shell command line. Built in place: "'" + p.string() + "'" trips
//! GCC 12's -Wrestrict false positive at -O2.
inline std::string shell_quote(const std::filesystem::path& p) {
  std::string q = p.string();
  q.insert(q.begin(), '\'');
  q.push_back('\'');
  return q;
}

//! The whole file, bytes as they are.
inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("rectatlas_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline PolygonSoup make_soup(std::vector<Eigen::Vector3d> positions,
                             std::initializer_list<std::initializer_list<std::uint32_t>> faces) {
  PolygonSoup soup;
  soup.positions = std::move(positions);
  for (const auto& f : faces) {
    const std::vector<std::uint32_t> v(f);
    soup.add_face(v.data(), v.size());
  }
  return soup;
}

//! Unit square in z = 0 as two triangles: (0,0) (1,0) (1,1) (0,1).
inline Mesh unit_square() {
  const std::array<Index, 3> tris[] = {{0, 1, 2}, {0, 2, 3}};
  return Mesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, tris);
}

//! Closed tetrahedron, outward oriented.
inline Mesh tetra() {
  const std::array<Index, 3> tris[] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  return Mesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, tris);
}

//! A Moebius band of n quads (as 2n triangles): non-orientable.
inline PolygonSoup moebius(int n = 8) {
  PolygonSoup soup;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const double twist = a / 2.0;
    for (int s : {-1, 1}) {
      const double r = 1.0 + 0.3 * s * std::cos(twist);
      soup.positions.emplace_back(r * std::cos(a), r * std::sin(a), 0.3 * s * std::sin(twist));
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto a0 = static_cast<std::uint32_t>(2 * i), a1 = a0 + 1;
    // The last quad joins the first with the sides swapped: that is the twist.
    const bool last = i == n - 1;
    const std::uint32_t b0 = last ? 1 : a0 + 2, b1 = last ? 0 : a0 + 3;
    const std::uint32_t t0[3] = {a0, b0, b1};
    const std::uint32_t t1[3] = {a0, b1, a1};
    soup.add_face(t0, 3);
    soup.add_face(t1, 3);
  }
  return soup;
}

}  // namespace rectatlas::test
