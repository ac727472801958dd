// PLY reader: ASCII and both binary byte orders built in the test, every scalar type, skipped
// properties and elements, and every error message.

#include <gtest/gtest.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace rectatlas {
namespace {

using io::parse_ply;
using Indices = std::vector<std::uint32_t>;

std::string ply_error(const std::string& bytes) {
  try {
    parse_ply(bytes, "t.ply");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Appends binary values in either byte order.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_(big_endian) {}
  template <class T>
  Bytes& put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_ == (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    data.append(b, sizeof(T));
    return *this;
  }
  std::string data;

 private:
  bool big_;
};

const std::string kAsciiHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kAsciiVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

TEST(ReadPly, AsciiWithExtrasSkipped) {
  const PolygonSoup s = parse_ply(
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info anything\r\n"
      "element vertex 4\r\nproperty double nx\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nproperty uchar red\r\nproperty list uchar float weights\r\n"
      "element face 2\r\nproperty uchar flags\r\nproperty list uchar int vertex_indices\r\n"
      "property list int int corner_ids\r\n"
      "element edge 1\r\nproperty list uchar int pair\r\nproperty int crease\r\n"
      "end_header\r\n"
      "9 0 0 0 255 0\r\n9 1.5 0 0 255 2 0.5 0.5\r\n9 1 1 0 255 0\r\n9 0 1 -2.25 255 0\r\n"
      "7 3 0 1 2 0\r\n7 4 0 1 2 3 2 5 6\r\n"
      "2 0 1 5\r\n",
      "t.ply");
  ASSERT_EQ(s.positions.size(), 4U);
  EXPECT_EQ(s.positions[1], Eigen::Vector3d(1.5, 0, 0));
  EXPECT_EQ(s.positions[3], Eigen::Vector3d(0, 1, -2.25));
  EXPECT_EQ(s.face_start, (Indices{0, 3, 7}));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 0, 1, 2, 3}));
}

TEST(ReadPly, AsciiValuesMaySpanLines) {
  const PolygonSoup s =
      parse_ply(kAsciiHeader + "0 0\n0 1 0 0 1 1 0 0 1 0\n3 0 1\n2\n3 0 2 3\n", "t.ply");
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 0, 2, 3}));
}

// Binary file with every scalar type in the vertex element and a skipped element with lists.
std::string binary_all_types(bool big) {
  std::string header = std::string("ply\nformat ") +
                       (big ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\n"
                       "element material 1\nproperty list ushort short name\n"
                       "element vertex 3\n"
                       "property char a\nproperty uchar b\nproperty short c\nproperty ushort d\n"
                       "property int e\nproperty uint f\nproperty double x\nproperty float32 y\n"
                       "property int16 z\nproperty list uint8 float64 extra\n"
                       "element face 1\nproperty list int32 uint16 vertex_index\n"
                       "property float64 quality\n"
                       "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
                       "end_header\n";
  Bytes b(big);
  b.put<std::uint16_t>(2).put<std::int16_t>(7).put<std::int16_t>(8);  // material
  const double xs[3] = {0.1, -1e300, 5e-324};
  const float ys[3] = {0.25F, -3.5F, 1e30F};
  const std::int16_t zs[3] = {-32768, 0, 32767};
  for (int i = 0; i < 3; ++i) {
    b.put<std::int8_t>(-1).put<std::uint8_t>(2).put<std::int16_t>(-3).put<std::uint16_t>(4);
    b.put<std::int32_t>(-5).put<std::uint32_t>(6).put(xs[i]).put(ys[i]).put(zs[i]);
    b.put<std::uint8_t>(static_cast<std::uint8_t>(i));
    for (int k = 0; k < i; ++k) b.put<double>(k);
  }
  b.put<std::int32_t>(3).put<std::uint16_t>(2).put<std::uint16_t>(0).put<std::uint16_t>(1);
  b.put<double>(0.5);
  b.put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(1).put<std::int32_t>(2);
  return header + b.data;
}

TEST(ReadPly, BinaryLittleAndBigEndianAllTypes) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    const PolygonSoup s = parse_ply(binary_all_types(big), "t.ply");
    ASSERT_EQ(s.positions.size(), 3U);
    EXPECT_EQ(s.positions[0], Eigen::Vector3d(0.1, 0.25, -32768));
    EXPECT_EQ(s.positions[1], Eigen::Vector3d(-1e300, -3.5, 0));
    EXPECT_EQ(s.positions[2], Eigen::Vector3d(5e-324, static_cast<double>(1e30F), 32767));
    EXPECT_EQ(s.face_vertices, (Indices{2, 0, 1}));
  }
}

// A little-endian float/int PLY: what most tools write.
std::string binary_quads(std::uint8_t corners_of_face1, std::int32_t index, float coordinate) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  Bytes b(false);
  const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, coordinate}};
  for (const auto& p : v) b.put(p[0]).put(p[1]).put(p[2]);
  b.put<std::uint8_t>(4).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  b.put<std::int32_t>(3);
  b.put<std::uint8_t>(corners_of_face1);
  for (std::uint8_t c = 0; c < corners_of_face1; ++c) b.put<std::int32_t>(c == 0 ? index : c);
  return s + b.data;
}

TEST(ReadPly, BinaryQuadsStayQuads) {
  const PolygonSoup s = parse_ply(binary_quads(3, 0, 0.0F), "t.ply");
  EXPECT_EQ(s.face_start, (Indices{0, 4, 7}));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 3, 0, 1, 2}));
}

TEST(ReadPly, BinaryCrlfHeader) {
  std::string text = binary_quads(3, 0, 0.0F);
  std::string crlf;
  const std::size_t data = text.find("end_header\n") + 11;
  for (std::size_t i = 0; i < data; ++i) {
    if (text[i] == '\n') crlf += '\r';
    crlf += text[i];
  }
  crlf += text.substr(data);
  EXPECT_EQ(parse_ply(crlf, "t.ply").face_vertices, (Indices{0, 1, 2, 3, 0, 1, 2}));
}

TEST(ReadPly, BinaryErrors) {
  EXPECT_EQ(ply_error(binary_quads(2, 0, 0.0F)),
            "t.ply: face 1: has 2 vertex indices, expected at least 3");
  EXPECT_EQ(ply_error(binary_quads(3, 4, 0.0F)),
            "t.ply: face 1: vertex index 4 is out of range: the file has 4 vertices");
  EXPECT_EQ(ply_error(binary_quads(3, -1, 0.0F)),
            "t.ply: face 1: vertex index -1 is out of range: the file has 4 vertices");
  EXPECT_EQ(ply_error(binary_quads(3, 0, std::numeric_limits<float>::quiet_NaN())),
            "t.ply: vertex 3: coordinate is NaN");
  EXPECT_EQ(ply_error(binary_quads(3, 0, std::numeric_limits<float>::infinity())),
            "t.ply: vertex 3: coordinate is infinite");
  const std::string full = binary_quads(3, 0, 0.0F);
  EXPECT_EQ(ply_error(full.substr(0, full.size() - 1)), "t.ply: the file ends after 1 of 2 faces");
  EXPECT_EQ(ply_error(full.substr(0, full.size() - 13)), "t.ply: the file ends after 1 of 2 faces");
  EXPECT_EQ(ply_error(full.substr(0, full.size() - 14)), "t.ply: the file ends after 0 of 2 faces");
  // Vertices and one face byte cut: the size check sees the vertices cannot fit.
  const std::size_t header = full.find("end_header\n") + 11;
  EXPECT_EQ(ply_error(full.substr(0, header + 40)),
            "t.ply:3: the header declares 4 vertices, but the file has room for at most 3 (40 "
            "bytes left for them, at least 12 bytes each)");

  std::string negative =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list char int vertex_indices\nend_header\n";
  negative += std::string(36, '\0');
  negative += '\xff';
  negative += std::string(12, '\0');
  EXPECT_EQ(ply_error(negative), "t.ply: face 0: list has a negative count -1");
}

TEST(ReadPly, HugeCountsFailBeforeAllocating) {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\n"
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(ply_error(header + std::string(13, '\0')),
            "t.ply:3: the header declares 2147483648 vertices, but the file has room for at most 1 "
            "(13 bytes left for them, at least 12 bytes each)");
  // A face count the bytes after the vertices cannot hold.
  std::string faces =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 9223372036854775807\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(ply_error(faces),
            "t.ply:7: the header declares 9223372036854775807 faces, but the file has room for at "
            "most 4 (8 bytes left for them, at least 2 bytes each)");
  // Elements without properties take no bytes, whatever their count: they are not looped over.
  std::string empty_element =
      "ply\nformat binary_little_endian 1.0\nelement nothing "
      "9223372036854775807\n" +
      binary_quads(3, 0, 0.0F).substr(36);
  EXPECT_EQ(parse_ply(empty_element, "t.ply").num_faces(), 2U);
  // A list count the rest of an ASCII file cannot hold.
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "255 0 1 2\n"),
            "t.ply:14: list count 255 is larger than the rest of the file can hold");
}

// An impossible count is named even when the file also has no faces: that it has none follows
// from the count, not the other way round.
TEST(ReadPly, ImpossibleCountsAreNamedBeforeMissingFaces) {
  const std::string vertices =
      "element vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n";
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\n" + vertices + "end_header\n0 0 0\n"),
            "t.ply:3: the header declares 4000000000 vertices, but the file has room for at most "
            "1 (6 bytes left for them, at least 6 bytes each)");
  EXPECT_EQ(ply_error("ply\nformat binary_little_endian 1.0\n" + vertices + "end_header\n" +
                      std::string(12, '\0')),
            "t.ply:3: the header declares 4000000000 vertices, but the file has room for at most "
            "1 (12 bytes left for them, at least 12 bytes each)");
  EXPECT_EQ(ply_error("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 4000000000\n"
                      "property list uchar int vertex_indices\nend_header\n" +
                      std::string(36 + 13, '\0')),
            "t.ply:7: the header declares 4000000000 faces, but the file has room for at most 13 "
            "(13 bytes left for them, at least 1 byte each)");
  // A count the file can hold, and no faces: that is what is wrong.
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n0 0 0\n"),
            "t.ply: the file has no faces");
}

TEST(ReadPly, ByteOrderMarkBeforeTheHeader) {
  const PolygonSoup ascii =
      parse_ply("\xEF\xBB\xBF" + kAsciiHeader + kAsciiVertices + "3 0 1 2\n3 0 2 3\n", "t.ply");
  EXPECT_EQ(ascii.positions[0], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(ascii.face_vertices, (Indices{0, 1, 2, 0, 2, 3}));
  const PolygonSoup binary = parse_ply("\xEF\xBB\xBF" + binary_quads(3, 0, 0.0F), "t.ply");
  EXPECT_EQ(binary.positions[3], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(binary.face_vertices, (Indices{0, 1, 2, 3, 0, 1, 2}));
}

TEST(ReadPly, AsciiErrors) {
  EXPECT_EQ(ply_error(kAsciiHeader + "0 0 0\n1 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"),
            "t.ply:12: vertex coordinate is NaN");
  EXPECT_EQ(ply_error(kAsciiHeader + "0 0 0\n1 0 inf\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"),
            "t.ply:11: vertex coordinate is infinite");
  EXPECT_EQ(ply_error(kAsciiHeader + "0 0 0\n1 0 abc\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"),
            "t.ply:11: expected a number for the vertex property 'z', found 'abc'");
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "3 0 1 2\n3 0 2 4\n"),
            "t.ply:15: vertex index 4 is out of range: the file has 4 vertices");
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "3 0 1 2\n3 0 2 x\n"),
            "t.ply:15: expected a vertex index, found 'x'");
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "3 0 1 2\n-1 0 2\n"),
            "t.ply:15: list has a negative count -1");
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "3 0 1 2\n2 0 2\n"),
            "t.ply:15: face has 2 vertex indices, expected at least 3");
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "3 0 1 2\n3 0 2"),
            "t.ply:15: the file ends after 1 of 2 faces");
  EXPECT_EQ(ply_error(kAsciiHeader + kAsciiVertices + "3 0 1 2\n3.5 0 2 3\n"),
            "t.ply:15: expected a list count, found '3.5'");
}

TEST(ReadPly, HeaderErrors) {
  EXPECT_EQ(ply_error("plx\nformat ascii 1.0\n"),
            "t.ply:1: expected 'ply' on the first line, found 'plx'");
  EXPECT_EQ(ply_error(""), "t.ply:1: expected 'ply' on the first line, found the end of the file");
  EXPECT_EQ(ply_error("ply\nformat binary_middle_endian 1.0\nend_header\n"),
            "t.ply:2: unknown PLY format 'binary_middle_endian': expected ascii, "
            "binary_little_endian or binary_big_endian");
  EXPECT_EQ(ply_error("ply\nelement vertex 1\n"),
            "t.ply:2: expected a 'format' line after 'ply', found 'element'");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nend_header\n"), "t.ply: the file has no faces");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"),
            "t.ply:5: the header has no 'end_header' line");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nproperty float x\n"),
            "t.ply:3: a property comes before any element");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n"),
            "t.ply:4: unknown property type 'real': expected char, uchar, short, ushort, int, "
            "uint, float, double or a sized name such as int32");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement face 1\nproperty list float int v\n"),
            "t.ply:4: list count type 'float' is not an integer type");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex -1\n"),
            "t.ply:3: expected a non-negative element count, found '-1'");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nwhatever\n"),
            "t.ply:3: unknown header keyword 'whatever': expected format, element, property, "
            "comment, obj_info or end_header");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                      "property float y\nend_header\n"),
            "t.ply:3: the vertex element has no scalar 'z' property");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int verts\n"
                      "end_header\n"),
            "t.ply:3: the face element has no 'vertex_indices' or 'vertex_index' list");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement face 1\n"
                      "property list uchar float vertex_indices\nend_header\n"),
            "t.ply:3: the face vertex indices are not an integer type");
  EXPECT_EQ(ply_error("ply\nformat ascii 1.0\nelement face 0\n"
                      "property list uchar int vertex_indices\nend_header\n"),
            "t.ply: the file has no faces");
}

}  // namespace
}  // namespace rectatlas
