// OFF and STL readers: header variants, ASCII and binary STL built in the test, vertex merging,
// and every error message.

#include <gtest/gtest.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace rectatlas {
namespace {

using io::parse_off;
using io::parse_stl;
using Indices = std::vector<std::uint32_t>;

template <class Parse>
std::string error_of(Parse parse, const std::string& bytes, const std::string& source) {
  try {
    parse(bytes, source);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
std::string off_error(const std::string& b) { return error_of(parse_off, b, "t.off"); }
std::string stl_error(const std::string& b) { return error_of(parse_stl, b, "t.stl"); }

// ---- OFF ----------------------------------------------------------------------------------

TEST(ReadOff, PlainWithCommentsAndPolygons) {
  const PolygonSoup s = parse_off(
      "# leading comment\nOFF\n# counts next\n5 2 0\n"
      "0 0 0\n1 0 0\n1 1 0 # trailing comment\n\n0 1 0\n0.5 2 -1e-3\n"
      "4 0 1 2 3\n3 2 4 3 255 0 0\n",
      "t.off");
  ASSERT_EQ(s.positions.size(), 5U);
  EXPECT_EQ(s.positions[4], Eigen::Vector3d(0.5, 2, -1e-3));
  EXPECT_EQ(s.face_start, (Indices{0, 4, 7}));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 3, 2, 4, 3}));
}

TEST(ReadOff, HeaderVariants) {
  const std::string faces = "3 0 1 2\n";
  // Counts on the header line; edge count absent; CRLF.
  EXPECT_EQ(parse_off("OFF 3 1\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n", "t.off").num_faces(),
            1U);
  const PolygonSoup c = parse_off(
      "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
      "0 1 0 0 0 255 255\n" +
          faces,
      "t.off");
  EXPECT_EQ(c.positions[1], Eigen::Vector3d(1, 0, 0));
  const PolygonSoup n =
      parse_off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n" + faces, "t.off");
  EXPECT_EQ(n.positions[2], Eigen::Vector3d(0, 1, 0));
  const PolygonSoup cn = parse_off(
      "CNOFF\n3 1 0\n0 0 0 0 0 1 1 0 0 1\n1 0 0 0 0 1 1 0 0 1\n0 1 0 0 0 1 1 0 0 1\n" + faces,
      "t.off");
  EXPECT_EQ(cn.positions.size(), 3U);
  const PolygonSoup st =
      parse_off("STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n" + faces, "t.off");
  EXPECT_EQ(st.face_vertices, (Indices{0, 1, 2}));
  const PolygonSoup h = parse_off("4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 4 0 4\n" + faces, "t.off");
  EXPECT_EQ(h.positions[1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(h.positions[2], Eigen::Vector3d(0, 1, 0));
}

TEST(ReadOff, Errors) {
  const std::string v3 = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(off_error("OFX\n"),
            "t.off:1: expected an OFF header such as OFF, COFF, NOFF, CNOFF, STOFF or 4OFF, "
            "found 'OFX'");
  EXPECT_EQ(off_error("XOFF\n"),
            "t.off:1: expected an OFF header such as OFF, COFF, NOFF, CNOFF, STOFF or 4OFF, "
            "found 'XOFF'");
  EXPECT_EQ(off_error(""), "t.off:1: the file is empty: expected an 'OFF' header");
  EXPECT_EQ(off_error("nOFF\n3\n"), "t.off:1: n-dimensional OFF ('nOFF') is not supported");
  EXPECT_EQ(off_error("OFF BINARY\n"), "t.off:1: binary OFF is not supported");
  EXPECT_EQ(off_error("OFF\n"),
            "t.off:2: expected the vertex and face counts, found the end of the file");
  EXPECT_EQ(off_error("OFF\n3 x 0\n"),
            "t.off:2: expected a non-negative integer for the face count, found 'x'");
  EXPECT_EQ(off_error("OFF\n-3 1 0\n"),
            "t.off:2: expected a non-negative integer for the vertex count, found '-3'");
  EXPECT_EQ(off_error("OFF\n3 1 0 7\n"), "t.off:2: expected the end of the counts line, found '7'");
  EXPECT_EQ(off_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "t.off: the file has no faces");
  EXPECT_EQ(off_error("OFF\n1000000000 1 0\n0 0 0\n"),
            "t.off:3: the header declares 1000000000 vertices, but the file has room for at most 3 "
            "(6 bytes left for them, at least 2 bytes each)");
  EXPECT_EQ(off_error("OFF\n1 1000 0\n0 0 0\n3 0 0 0\n"),
            "t.off:3: the header declares 1000 faces, but the file has room for at most 6 (12 "
            "bytes left for them, at least 2 bytes each)");
  // Counts on the header line are checked the same way, before "no faces".
  EXPECT_EQ(off_error("OFF 4000000000 0 0\n0 0 0\n"),
            "t.off:2: the header declares 4000000000 vertices, but the file has room for at most 3 "
            "(6 bytes left for them, at least 2 bytes each)");
  EXPECT_EQ(off_error("OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
            "t.off:3: the header declares 4000000000 faces, but the file has room for at most 10 "
            "(20 bytes left for them, at least 2 bytes each)");
  EXPECT_EQ(off_error("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n"),
            "t.off:6: the file ends after 3 of 4 vertices");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n"),
            "t.off:6: the file ends after 0 of 1 faces");
  // Blank lines between records are skipped: "3 0 1 2" is the third vertex, not a face.
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n\n\n\n\n\n\n\n3 0 1 2\n"),
            "t.off:13: the file ends after 0 of 1 faces");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"),
            "t.off:4: expected a number for the z coordinate, found the end of the line");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
            "t.off:4: vertex coordinate is NaN");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n"),
            "t.off:4: vertex coordinate is infinite");
  EXPECT_EQ(off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0 red\n3 0 1 2\n"),
            "t.off:5: expected a number for a vertex normal, colour or texture coordinate, "
            "found 'red'");
  EXPECT_EQ(off_error(v3 + "2 0 1\n"), "t.off:6: face has 2 vertex indices, expected at least 3");
  EXPECT_EQ(off_error(v3 + "3 0 1 3\n"),
            "t.off:6: vertex index 3 is out of range: the file has 3 vertices");
  EXPECT_EQ(off_error(v3 + "3 0 -1 2\n"),
            "t.off:6: vertex index -1 is out of range: the file has 3 vertices");
  EXPECT_EQ(off_error(v3 + "4 0 1 2\n"),
            "t.off:6: expected vertex index 4 of 4, found the end of the line");
  EXPECT_EQ(off_error(v3 + "3 0 1 x\n"), "t.off:6: expected vertex index 3 of 3, found 'x'");
  EXPECT_EQ(off_error(v3 + "three 0 1 2\n"),
            "t.off:6: expected the face's vertex count, found 'three'");
  EXPECT_EQ(off_error(v3 + "3 0 1 2 0.5 green\n"),
            "t.off:6: expected a number for a face colour value, found 'green'");
  EXPECT_EQ(off_error(v3 + "1000 0 1 2\n"),
            "t.off:6: face vertex count 1000 is larger than the rest of the file can hold");
}

// ---- STL ----------------------------------------------------------------------------------

using Triangle = std::array<std::array<float, 3>, 3>;

std::string binary_stl(const std::vector<Triangle>& triangles, const std::string& header = "") {
  std::string s = header;
  s.resize(80, ' ');
  const auto n = static_cast<std::uint32_t>(triangles.size());
  s.append(reinterpret_cast<const char*>(&n), 4);  // the tests run on little-endian hosts
  for (const Triangle& t : triangles) {
    const float normal[3] = {0, 0, 1};
    s.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto& corner : t) s.append(reinterpret_cast<const char*>(corner.data()), 12);
    s.append(2, '\0');
  }
  return s;
}

const std::vector<Triangle> kSquare = {
    Triangle{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}},
    Triangle{{{0, 0, 0}, {1, 1, 0}, {-0.0F, 1, 0}}},  // -0 merges with +0
};

TEST(ReadStl, BinaryMergesIdenticalPositionsInFirstOccurrenceOrder) {
  // The header starts with "solid", as many binary exporters write: the size rule wins.
  const PolygonSoup s = parse_stl(binary_stl(kSquare, "solid binary"), "t.stl");
  ASSERT_EQ(s.positions.size(), 4U);
  EXPECT_EQ(s.positions[2], Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(s.positions[3], Eigen::Vector3d(0, 1, 0));
  EXPECT_FALSE(std::signbit(s.positions[3].x()));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 0, 2, 3}));
}

TEST(ReadStl, BinaryManyTrianglesGrowTheMergeTable) {
  std::vector<Triangle> fan;
  for (int i = 0; i < 5000; ++i)
    fan.push_back(
        Triangle{{{0, 0, 0}, {static_cast<float>(i), 1, 0}, {static_cast<float>(i + 1), 1, 0}}});
  const PolygonSoup s = parse_stl(binary_stl(fan), "t.stl");
  EXPECT_EQ(s.positions.size(), 5002U);
  EXPECT_EQ(s.num_faces(), 5000U);
  EXPECT_EQ(s.face_vertices[3 * 4999 + 2], 5001U);
}

TEST(ReadStl, Ascii) {
  const std::string text =
      "solid square\r\n"
      "  facet normal 0 0 1\r\n    outer loop\r\n      vertex 0 0 0\r\n      vertex 1 0 0\r\n"
      "      vertex 1 1 0\r\n    endloop\r\n  endfacet\r\n"
      "  FACET NORMAL 0 0 1\n OUTER LOOP\n VERTEX 0 0 0\n VERTEX 1 1 0\n VERTEX 0 1 0\n"
      "      vertex -0.5 0.5 0\n ENDLOOP\n ENDFACET\n"
      "endsolid square\n"
      "solid second\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\n"
      "endloop\nendfacet\nendsolid\n";
  const PolygonSoup s = parse_stl(text, "t.stl");
  ASSERT_EQ(s.positions.size(), 6U);
  EXPECT_EQ(s.positions[4], Eigen::Vector3d(-0.5, 0.5, 0));
  EXPECT_EQ(s.face_start, (Indices{0, 3, 7, 10}));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 0, 2, 3, 4, 0, 1, 5}));
}

TEST(ReadStl, BinaryErrors) {
  const std::string full = binary_stl(kSquare);
  EXPECT_EQ(stl_error(full.substr(0, full.size() - 1)),
            "t.stl: the file ends after 1 of 2 triangles");
  EXPECT_EQ(stl_error(full + "x"),
            "t.stl: the binary STL header declares 2 triangles (184 bytes) but the file is 185 "
            "bytes long");
  EXPECT_EQ(stl_error("\x01\x02garbage"),
            "t.stl: the file is 9 bytes long, too short for a binary STL (at least 84 bytes) and "
            "not ASCII STL");
  EXPECT_EQ(stl_error(binary_stl({})), "t.stl: the file has no faces");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(stl_error(binary_stl({kSquare[0], Triangle{{{0, 0, 0}, {1, nan, 0}, {1, 1, 0}}}})),
            "t.stl: triangle 1: vertex coordinate is NaN");
  EXPECT_EQ(stl_error(binary_stl({Triangle{{{0, 0, inf}, {1, 0, 0}, {1, 1, 0}}}})),
            "t.stl: triangle 0: vertex coordinate is infinite");
  // A truncated binary file whose header starts with "solid" is still read as binary.
  const std::string solid = binary_stl(kSquare, "solid x");
  EXPECT_EQ(stl_error(solid.substr(0, 150)), "t.stl: the file ends after 1 of 2 triangles");
}

TEST(ReadStl, AsciiErrors) {
  const std::string head = "solid s\nfacet normal 0 0 1\nouter loop\n";
  EXPECT_EQ(stl_error("solid s\nendsolid s\n"), "t.stl: the file has no faces");
  EXPECT_EQ(stl_error("solid s\nfacet normal 0 0 1\n"),
            "t.stl:3: expected 'outer', found the end of the file");
  EXPECT_EQ(stl_error(head + "vertex 0 0 0\nvertex 1 x 0\n"),
            "t.stl:5: expected a number for the y coordinate, found 'x'");
  EXPECT_EQ(stl_error(head + "vertex 0 0 0\nvertex 1 0\n"),
            "t.stl:5: expected a number for the z coordinate, found the end of the line");
  EXPECT_EQ(stl_error(head + "vertex 0 0 nan\n"), "t.stl:4: vertex coordinate is NaN");
  EXPECT_EQ(stl_error(head + "vertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n"),
            "t.stl:6: facet has 2 vertices, expected at least 3");
  EXPECT_EQ(stl_error(head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendsolid\n"),
            "t.stl:8: expected 'endfacet', found 'endsolid'");
  EXPECT_EQ(stl_error(head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nend\n"),
            "t.stl:7: expected 'vertex' or 'endloop', found 'end'");
  EXPECT_EQ(stl_error("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                      "vertex 0 1 0\nendloop\nendfacet\n"),
            "t.stl:9: expected 'facet' or 'endsolid', found the end of the file");
  EXPECT_EQ(stl_error("solid s\nface normal 0 0 1\n"),
            "t.stl:2: expected 'facet' or 'endsolid', found 'face'");
  EXPECT_EQ(stl_error("solid s\nfacet normal a 0 1\n"),
            "t.stl:2: expected a number for the normal's x, found 'a'");
}

}  // namespace
}  // namespace rectatlas
