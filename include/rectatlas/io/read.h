#pragma once
//! \file read.h
//! \brief Mesh readers (OBJ, PLY, OFF, STL).
//!
//! Readers return the file's PolygonSoup unchanged (no repair); they throw InputError naming the
//! file and the line (text formats) or element (binary formats) for anything they cannot read:
//! unparsable tokens, NaN/Inf coordinates, face indices out of range, faces with fewer than three
//! corners, truncated files, header counts larger than the file. They never allocate more than a
//! small multiple of the input's size, whatever a header claims. A UTF-8 byte-order mark at the
//! start of a text file (or a PLY header) is skipped. What a reader reads past without failing
//! but that may matter (OBJ lines with unknown keywords) is noted in PolygonSoup::warnings.

#include <rectatlas/mesh/mesh.h>
#include <rectatlas/mesh/repair.h>
#include <rectatlas/mesh/soup.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rectatlas::io {

enum class Format { kAuto, kObj, kPly, kOff, kStl };

//! Format from a file name's extension (case-insensitive); kAuto when unknown.
Format format_from_extension(std::string_view path);

//! The format the content says, for a file whose name does not: a `ply` first line, an `OFF`
//! header, a binary STL's size, `solid`, or an OBJ keyword on the first non-comment line (after a
//! UTF-8 byte-order mark); kAuto when none matches.
Format sniff_format(std::string_view bytes);

struct ReadOptions {
  Format format = Format::kAuto;  //!< kAuto: by extension, then by content (magic bytes)
};

//! Reads a whole file into memory. \throws InputError when it cannot be opened or read.
std::string read_file_bytes(const std::string& path);

//! Reads any supported format. \throws InputError (see the file comment).
PolygonSoup read_soup(const std::string& path, const ReadOptions& options = {});

//! Parsers over bytes already in memory; `source` names them in messages (a path, or "<memory>").
//! Polygons are kept as they are (triangulation happens in mesh::repair).
PolygonSoup parse_obj(std::string_view bytes, const std::string& source);
PolygonSoup parse_ply(std::string_view bytes, const std::string& source);
PolygonSoup parse_off(std::string_view bytes, const std::string& source);
PolygonSoup parse_stl(std::string_view bytes, const std::string& source);

//! read_soup() then mesh::repair() with repair.source set to the path, so every message names
//! the file. \throws InputError
mesh::RepairResult read_mesh(const std::string& path, const ReadOptions& read = {},
                             mesh::RepairOptions repair = {});

}  // namespace rectatlas::io
