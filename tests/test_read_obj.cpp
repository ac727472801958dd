// OBJ reader: every supported construct and every error message, on in-memory files.

#include <gtest/gtest.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <string>
#include <vector>

namespace rectatlas {
namespace {

using io::parse_obj;
using Indices = std::vector<std::uint32_t>;

// what() of the InputError that parsing `text` throws, or "no error".
std::string obj_error(const std::string& text) {
  try {
    parse_obj(text, "t.obj");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReadObj, TriangleWithAllVertexForms) {
  const PolygonSoup s = parse_obj(
      "# a comment\n"
      "v 0 0 0\n"
      "v 1.5 -2e-3 +3\n"
      "v 0 1 0 1.0\n"         // w
      "v 0 0 1 0.5 0.25 1\n"  // colour
      "\n"
      "f 1 2 3\n"
      "f 1 3 4 # trailing comment\n",
      "t.obj");
  ASSERT_EQ(s.positions.size(), 4U);
  EXPECT_EQ(s.positions[1], Eigen::Vector3d(1.5, -2e-3, 3.0));
  EXPECT_EQ(s.positions[3], Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(s.num_faces(), 2U);
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(s.face_start, (Indices{0, 3, 6}));
  EXPECT_TRUE(s.face_texcoords.empty());
  EXPECT_TRUE(s.face_normals.empty());
  EXPECT_TRUE(s.face_groups.empty());
  EXPECT_TRUE(s.group_names.empty());
}

TEST(ReadObj, CoordinatesAreExact) {
  const PolygonSoup s =
      parse_obj("v 0.1 0.30000000000000004 1e-310\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj");
  EXPECT_EQ(s.positions[0].x(), 0.1);
  EXPECT_EQ(s.positions[0].y(), 0.30000000000000004);
  EXPECT_EQ(s.positions[0].z(), 1e-310);  // subnormal: from_chars range path
}

TEST(ReadObj, CornerFormsTexcoordsAndNormals) {
  const PolygonSoup s = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1\nvt 0 1 0\n"
      "vn 0 0 1\nvn 0 0 -1\n"
      "f 1 2 3\n"           // no texcoords, no normals
      "f 2/2 4/1 3/3\n"     // texcoords
      "f 1//1 2//2 3//1\n"  // normals
      "f 2/1/2 4/2/1 3/3/2\n",
      "t.obj");
  ASSERT_EQ(s.texcoords.size(), 3U);
  EXPECT_EQ(s.texcoords[1], Eigen::Vector2d(1, 0));  // v defaults to 0
  ASSERT_EQ(s.normals.size(), 2U);
  EXPECT_EQ(s.normals[1], Eigen::Vector3d(0, 0, -1));
  const std::uint32_t n = kNoIndex;
  EXPECT_EQ(s.face_texcoords, (Indices{n, n, n, 1, 0, 2, n, n, n, 0, 1, 2}));
  EXPECT_EQ(s.face_normals, (Indices{n, n, n, n, n, n, 0, 1, 0, 1, 0, 1}));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 1, 3, 2, 0, 1, 2, 1, 3, 2}));
}

TEST(ReadObj, NegativeIndicesCountBackFromTheLine) {
  const PolygonSoup s = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\n"
      "f -3/-3 -2/-2 -1/-1\n"
      "v 1 1 0\n"
      "f -3 -1 -2\n",
      "t.obj");
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2, 1, 3, 2}));
  const std::uint32_t n = kNoIndex;
  EXPECT_EQ(s.face_texcoords, (Indices{0, 1, 2, n, n, n}));
}

TEST(ReadObj, PolygonsStayPolygons) {
  const PolygonSoup s = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\n"
      "f 1 2 3 4\nf 1 4 5\nf 1 2 3 4 5\n",
      "t.obj");
  ASSERT_EQ(s.num_faces(), 3U);
  EXPECT_EQ(s.face_size(0), 4U);
  EXPECT_EQ(s.face_size(1), 3U);
  EXPECT_EQ(s.face_size(2), 5U);
  EXPECT_EQ(s.face_start, (Indices{0, 4, 7, 12}));
}

TEST(ReadObj, GroupsAndDefaultGroup) {
  const PolygonSoup s = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
      "f 1 2 3\n"  // before any g: "default"
      "g chart_0\nf 1 2 3\nf 1 2 3\n"
      "g  chart 1 \nf 1 2 3\n"
      "g chart_0\nf 1 2 3\n",
      "t.obj");
  ASSERT_EQ(s.group_names, (std::vector<std::string>{"default", "chart_0", "chart 1"}));
  EXPECT_EQ(s.face_groups, (Indices{0, 1, 1, 2, 1}));
  // A bare `g` means "default"; faces before the first `g` join that group.
  const PolygonSoup bare =
      parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng a\nf 1 2 3\ng\nf 1 2 3\n", "t.obj");
  ASSERT_EQ(bare.group_names, (std::vector<std::string>{"a", "default"}));
  EXPECT_EQ(bare.face_groups, (Indices{1, 0, 1}));
}

TEST(ReadObj, ExplicitDefaultGroupIsReused) {
  const PolygonSoup s =
      parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng a\nf 1 2 3\ng default\nf 1 2 3\n", "t.obj");
  ASSERT_EQ(s.group_names, (std::vector<std::string>{"a", "default"}));
  EXPECT_EQ(s.face_groups, (Indices{1, 0, 1}));
}

TEST(ReadObj, IgnoredKeywords) {
  const PolygonSoup s = parse_obj(
      "mtllib x.mtl\no thing\nusemtl red\ns 1\ns off\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvp 0.5\n"
      "l 1 2\np 1\ncurv 0 1 1 2\nunknown stuff here 1 2 abc\n"
      "f 1 2 3\n",
      "t.obj");
  EXPECT_EQ(s.positions.size(), 3U);
  EXPECT_EQ(s.num_faces(), 1U);
  EXPECT_TRUE(s.group_names.empty());
  EXPECT_EQ(s.warnings, std::vector<std::string>{
                            "1 line with an unknown keyword skipped: line 13 ('unknown')"});
}

// Every keyword of the OBJ specification that describes nothing kept is skipped in silence.
TEST(ReadObj, SpecificationKeywordsAreSkippedSilently) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (const char* k :
       {"o",         "s",     "usemtl",   "mtllib",   "l",      "p",      "vp",
        "cstype",    "deg",   "curv",     "curv2",    "surf",   "parm",   "trim",
        "hole",      "scrv",  "sp",       "end",      "bmat",   "step",   "call",
        "csh",       "lod",   "ctech",    "stech",    "maplib", "usemap", "shadow_obj",
        "trace_obj", "bevel", "c_interp", "d_interp", "con",    "mg"})
    text += std::string(k) + " 1 2\n";
  const PolygonSoup s = parse_obj(text, "t.obj");
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

// An unknown keyword may be a misspelt `v` or `f`: one warning names the first such line and
// counts them all.
TEST(ReadObj, UnknownKeywordsAreCountedInOneWarning) {
  const PolygonSoup s = parse_obj(
      "v 0 0 0\nv 1 0 0\nV 0 1 0\nv 0 1 0\nf 1 2 3\nF 1 2 3\nvx 1\n\xEF\xBB\xBFv 5 5 5\n", "t.obj");
  EXPECT_EQ(s.positions.size(), 3U);
  EXPECT_EQ(s.num_faces(), 1U);
  EXPECT_EQ(s.warnings, std::vector<std::string>{
                            "4 lines with unknown keywords skipped, the first line 3 ('V')"});
  // Upper-case keywords only: no faces, and the message says what was skipped.
  EXPECT_EQ(obj_error("V 0 0 0\nV 1 0 0\nV 0 1 0\nF 1 2 3\n"),
            "t.obj: the file has no faces (4 lines with unknown keywords skipped, the first line "
            "1 ('V'))");
}

// A byte-order mark glued to the first `v` made it an unknown keyword: the vertex was lost and
// every index after it pointed one vertex further (a wrong mesh, read without a word).
TEST(ReadObj, ByteOrderMarkIsSkipped) {
  const PolygonSoup s =
      parse_obj("\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n", "bom.obj");
  ASSERT_EQ(s.positions.size(), 4U);
  EXPECT_EQ(s.positions[0], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(s.positions[3], Eigen::Vector3d(5, 5, 5));
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2}));
  EXPECT_TRUE(s.warnings.empty());
  // After the mark, the first line is still line 1.
  EXPECT_EQ(obj_error("\xEF\xBB\xBFv x 0 0\n"),
            "t.obj:1: expected a number for the x coordinate, found 'x'");
}

TEST(ReadObj, CrlfLoneCrAndContinuation) {
  const PolygonSoup crlf = parse_obj("v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n", "t.obj");
  EXPECT_EQ(crlf.face_vertices, (Indices{0, 1, 2}));
  EXPECT_EQ(crlf.positions[1], Eigen::Vector3d(1, 0, 0));
  const PolygonSoup cr = parse_obj("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3", "t.obj");
  EXPECT_EQ(cr.face_vertices, (Indices{0, 1, 2}));
  const PolygonSoup cont =
      parse_obj("v 0 0 \\\n 0\nv 1 0 0\nv 0 1 0\nf 1 \\\r\n2 \\\n3\n", "t.obj");
  EXPECT_EQ(cont.positions.size(), 3U);
  EXPECT_EQ(cont.face_vertices, (Indices{0, 1, 2}));
  // Lines keep their numbers across a continuation.
  EXPECT_EQ(obj_error("v 0 0 \\\n0\nv x 0 0\n"),
            "t.obj:3: expected a number for the x coordinate, found 'x'");
}

TEST(ReadObj, ForwardReferencesAreAllowed) {
  const PolygonSoup s = parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "t.obj");
  EXPECT_EQ(s.face_vertices, (Indices{0, 1, 2}));
}

TEST(ReadObj, RepeatedIndicesAndUnusedVerticesAreKept) {
  // Not the reader's business: repair removes them and counts them.
  const PolygonSoup s = parse_obj("v 0 0 0\nv 1 0 0\nv 5 5 5\nf 1 1 2\n", "t.obj");
  EXPECT_EQ(s.face_vertices, (Indices{0, 0, 1}));
  EXPECT_EQ(s.positions.size(), 3U);
}

TEST(ReadObj, NumberErrors) {
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 abc 0\n"),
            "t.obj:2: expected a number for the y coordinate, found 'abc'");
  EXPECT_EQ(obj_error("v 1 2\n"),
            "t.obj:1: expected a number for the z coordinate, found the end of the line");
  EXPECT_EQ(obj_error("v 1 2"),
            "t.obj:1: expected a number for the z coordinate, found the end of the file");
  EXPECT_EQ(obj_error("v 1.0.0 2 3\n"),
            "t.obj:1: expected a number for the x coordinate, found '1.0.0'");
  EXPECT_EQ(obj_error("v 1 2 3 red\n"),
            "t.obj:1: expected a number for the w coordinate or a colour, found 'red'");
  EXPECT_EQ(obj_error("\n\nv 0 nan 0\n"), "t.obj:3: vertex coordinate is NaN");
  EXPECT_EQ(obj_error("v 0 0 -inf\n"), "t.obj:1: vertex coordinate is infinite");
  EXPECT_EQ(obj_error("v 0 0 1e999\n"), "t.obj:1: vertex coordinate is infinite");
  EXPECT_EQ(obj_error("vt\n"),
            "t.obj:1: expected a number for the u coordinate, found the end "
            "of the line");
  EXPECT_EQ(obj_error("vt 0 NaN\n"), "t.obj:1: texture coordinate is NaN");
  EXPECT_EQ(obj_error("vn 0 0 x\n"),
            "t.obj:1: expected a number for the z component of the normal, found 'x'");
  EXPECT_EQ(obj_error("vn 0 inf 0\n"), "t.obj:1: normal is infinite");
  EXPECT_EQ(obj_error("v 0 \x01\xff 0\n"),
            "t.obj:1: expected a number for the y coordinate, found '\\x01\\xff'");
}

TEST(ReadObj, FaceErrors) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(obj_error(v3 + "f 1 2 4\n"),
            "t.obj:4: face index 4 is out of range: the file has 3 vertices");
  EXPECT_EQ(obj_error(v3 + "f 1 2 4\nv 1 1 1\nf 1 2 9\n"),
            "t.obj:6: face index 9 is out of range: the file has 4 vertices");
  EXPECT_EQ(obj_error(v3 + "f -1 -2 -4\n"),
            "t.obj:4: face index -4 is out of range: 3 vertices precede this line");
  EXPECT_EQ(obj_error(v3 + "f 0 1 2\n"),
            "t.obj:4: face index 0 is invalid: OBJ indices start at 1");
  EXPECT_EQ(obj_error(v3 + "f 1/0 2 3\n"),
            "t.obj:4: texture coordinate index 0 is invalid: OBJ indices start at 1");
  EXPECT_EQ(obj_error(v3 + "vt 0 0\nf 1/2 2/1 3/1\n"),
            "t.obj:5: texture coordinate index 2 is out of range: the file has 1 texture "
            "coordinates");
  EXPECT_EQ(obj_error(v3 + "f 1//1 2//1 3//1\n"),
            "t.obj:4: normal index 1 is out of range: the file has 0 normals");
  EXPECT_EQ(obj_error(v3 + "f 1 2\n"), "t.obj:4: face has 2 corners, expected at least 3");
  EXPECT_EQ(obj_error(v3 + "f 1\n"), "t.obj:4: face has 1 corner, expected at least 3");
  EXPECT_EQ(obj_error(v3 + "f 1 2 abc\n"),
            "t.obj:4: expected a face corner such as 7, 7/2, 7//3 or 7/2/3, found 'abc'");
  EXPECT_EQ(obj_error(v3 + "f 1 2 3/1/1/1\n"),
            "t.obj:4: expected a face corner such as 7, 7/2, 7//3 or 7/2/3, found '3/1/1/1'");
  EXPECT_EQ(obj_error(v3 + "f 1 2 //1\n"),
            "t.obj:4: expected a face corner such as 7, 7/2, 7//3 or 7/2/3, found '//1'");
  EXPECT_EQ(obj_error(v3 + "f 1 2 3.0\n"),
            "t.obj:4: expected a face corner such as 7, 7/2, 7//3 or 7/2/3, found '3.0'");
  EXPECT_EQ(obj_error(v3 + "f 1 2 99999999999999999999\n"),
            "t.obj:4: expected a face corner such as 7, 7/2, 7//3 or 7/2/3, found "
            "'99999999999999999999'");
  EXPECT_EQ(obj_error(v3 + "f 1 2 4294967296\n"),
            "t.obj:4: face index 4294967296 is out of range: the file has 3 vertices");
}

TEST(ReadObj, NoFaces) {
  EXPECT_EQ(obj_error(""), "t.obj: the file has no faces");
  EXPECT_EQ(obj_error("# only a comment\nv 0 0 0\n"), "t.obj: the file has no faces");
}

TEST(ReadObj, MessagesWithoutSourceHaveNoLocationPrefix) {
  try {
    parse_obj("v a 0 0\n", "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1U);
    EXPECT_EQ(e.reason(), "expected a number for the x coordinate, found 'a'");
  }
}

TEST(ReadObj, LargeGeneratedGrid) {
  // 200 x 200 quads as triangles: counts and a spot check of indices.
  std::string text;
  const int n = 200;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      text += "v " + std::to_string(i) + " " + std::to_string(j) + " 0\n";
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
      text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      text += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  const PolygonSoup s = parse_obj(text, "grid.obj");
  EXPECT_EQ(s.positions.size(), static_cast<std::size_t>((n + 1) * (n + 1)));
  EXPECT_EQ(s.num_faces(), static_cast<std::size_t>(2 * n * n));
  EXPECT_EQ(s.positions.back(), Eigen::Vector3d(n, n, 0));
  EXPECT_EQ(s.face_vertices.back(), static_cast<std::uint32_t>((n + 1) * (n + 1) - 2));
}

}  // namespace
}  // namespace rectatlas
