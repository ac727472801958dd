// The text formats (OBJ, OFF, ASCII PLY, ASCII STL, and a binary PLY's header) as editors on
// other platforms write them: with a UTF-8 byte-order mark, "\r\n", a lone "\r", and all three
// mixed in one file. Every variant must read as exactly the same geometry as the plain "\n" file,
// through the parser, through read_soup by extension, and through the format sniffer (no
// extension).

#include <gtest/gtest.h>
#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "helpers.h"

namespace rectatlas {
namespace {

using Indices = std::vector<std::uint32_t>;

// A non-planar quad as two triangles, with coordinates that a lost or shifted vertex would not
// reproduce.
const std::vector<Eigen::Vector3d> kPositions = {
    {0.5, -1.25, 2}, {3, 0.125, -1}, {2.5, 4, 0.75}, {-1, 2, 1.5}};
const Indices kFaces = {0, 1, 2, 0, 2, 3};

const std::string kObj =
    "# square\nv 0.5 -1.25 2\nv 3 0.125 -1\nv 2.5 4 0.75\nv -1 2 1.5\nf 1 2 3\nf 1 3 4\n";
const std::string kOff =
    "OFF\n# square\n4 2 0\n0.5 -1.25 2\n3 0.125 -1\n2.5 4 0.75\n-1 2 1.5\n3 0 1 2\n3 0 2 3\n";
const std::string kPly =
    "ply\nformat ascii 1.0\ncomment square\nelement vertex 4\nproperty double x\n"
    "property double y\nproperty double z\nelement face 2\n"
    "property list uchar int vertex_indices\nend_header\n"
    "0.5 -1.25 2\n3 0.125 -1\n2.5 4 0.75\n-1 2 1.5\n3 0 1 2\n3 0 2 3\n";
const std::string kStl =
    "solid square\nfacet normal 0 0 1\nouter loop\nvertex 0.5 -1.25 2\nvertex 3 0.125 -1\n"
    "vertex 2.5 4 0.75\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\n"
    "vertex 0.5 -1.25 2\nvertex 2.5 4 0.75\nvertex -1 2 1.5\nendloop\nendfacet\n"
    "endsolid square\n";

// A binary little-endian PLY of the same square; its header lines are text.
std::string binary_ply() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\n"
      "property double y\nproperty double z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : kPositions)
    for (int k = 0; k < 3; ++k) s.append(reinterpret_cast<const char*>(&p[k]), 8);
  for (std::size_t f = 0; f < 2; ++f) {
    s += '\x03';
    for (std::size_t c = 0; c < 3; ++c) {
      const auto v = static_cast<std::int32_t>(kFaces[3 * f + c]);
      s.append(reinterpret_cast<const char*>(&v), 4);  // the tests run on little-endian hosts
    }
  }
  return s;
}

enum class Ending { kLf, kCrlf, kCr, kMixed };

// `text` with its "\n" line ends (those before `text_end`, the rest is kept as it is) replaced;
// kMixed cycles through "\r\n", "\r" and "\n".
std::string with_endings(const std::string& text, Ending ending, std::size_t text_end) {
  std::string out;
  int line = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n' || i >= text_end) {
      out += text[i];
      continue;
    }
    Ending e = ending;
    if (e == Ending::kMixed)
      e = line % 3 == 0 ? Ending::kCrlf : line % 3 == 1 ? Ending::kCr : Ending::kLf;
    ++line;
    out += e == Ending::kCrlf ? "\r\n" : e == Ending::kCr ? "\r" : "\n";
  }
  return out;
}

struct Variant {
  const char* name;
  bool bom;
  Ending ending;
};

const Variant kVariants[] = {
    {"lf", false, Ending::kLf},       {"bom", true, Ending::kLf},
    {"crlf", false, Ending::kCrlf},   {"bom crlf", true, Ending::kCrlf},
    {"cr", false, Ending::kCr},       {"bom cr", true, Ending::kCr},
    {"mixed", false, Ending::kMixed}, {"bom mixed", true, Ending::kMixed},
};

struct TextFormat {
  const char* name;
  const char* extension;
  std::string text;
  std::size_t text_end;  // line ends after this offset are binary data
  PolygonSoup (*parse)(std::string_view, const std::string&);
};

std::vector<TextFormat> formats() {
  const std::string binary = binary_ply();
  return {{"obj", ".obj", kObj, kObj.size(), io::parse_obj},
          {"off", ".off", kOff, kOff.size(), io::parse_off},
          {"ascii ply", ".ply", kPly, kPly.size(), io::parse_ply},
          {"binary ply", ".ply", binary, binary.find("end_header\n") + 11, io::parse_ply},
          {"ascii stl", ".stl", kStl, kStl.size(), io::parse_stl}};
}

void expect_square(const PolygonSoup& s) {
  EXPECT_EQ(s.positions, kPositions);
  EXPECT_EQ(s.face_vertices, kFaces);
  EXPECT_EQ(s.face_start, (Indices{0, 3, 6}));
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(ReadTextVariants, EveryFormatReadsTheSameGeometry) {
  const std::filesystem::path dir = test::scratch_dir("text_variants");
  for (const TextFormat& format : formats()) {
    for (const Variant& variant : kVariants) {
      SCOPED_TRACE(std::string(format.name) + ", " + variant.name);
      // A binary PLY's header ends the way its first line does ("end_header\r" then a data byte
      // 0x0a is not "\r\n"), so only mixed endings are out of its reach.
      if (format.text_end < format.text.size() && variant.ending == Ending::kMixed) continue;
      std::string bytes = with_endings(format.text, variant.ending, format.text_end);
      if (variant.bom) bytes.insert(0, "\xEF\xBB\xBF");
      expect_square(format.parse(bytes, "t"));
      const std::filesystem::path named = dir / (std::string("t") + format.extension);
      const std::filesystem::path unnamed = dir / "t";
      for (const auto& path : {named, unnamed}) {
        std::ofstream(path, std::ios::binary) << bytes;
        expect_square(io::read_soup(path.string()));
      }
      EXPECT_EQ(io::sniff_format(bytes), io::format_from_extension(named.string()));
    }
  }
  std::filesystem::remove_all(dir);
}

// The lines count the same whatever ends them, so messages name the same line.
TEST(ReadTextVariants, LineNumbersCountEveryEnding) {
  const std::string bad = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 x 0\nf 1 2 3\n";
  for (const Variant& variant : kVariants) {
    SCOPED_TRACE(variant.name);
    std::string bytes = with_endings(bad, variant.ending, bad.size());
    if (variant.bom) bytes.insert(0, "\xEF\xBB\xBF");
    try {
      io::parse_obj(bytes, "t.obj");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), "t.obj:4: expected a number for the y coordinate, found 'x'");
    }
  }
}

// A byte-order mark is skipped once, at the start; anywhere else it is a byte like any other.
TEST(ReadTextVariants, OnlyALeadingBomIsSkipped) {
  try {
    io::parse_off(
        "OFF\n\xEF\xBB\xBF"
        "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        "t.off");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "t.off:2: expected a non-negative integer for the vertex count, found "
                 "'\\xef\\xbb\\xbf3'");
  }
  EXPECT_EQ(io::sniff_format("\xEF\xBB\xBF\xEF\xBB\xBFsolid x\n"), io::Format::kAuto);
}

}  // namespace
}  // namespace rectatlas
