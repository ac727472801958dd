// libFuzzer target for io::sniff_format, the format choice for a file without a known extension,
// then the reader it picks (+ mesh::repair): every byte string must either be recognized and
// read, or be rejected with a rectatlas::Error, whatever format it resembles.

#include "fuzz_reader.h"

namespace {

rectatlas::PolygonSoup parse_sniffed(std::string_view bytes, const std::string& name) {
  using rectatlas::io::Format;
  switch (rectatlas::io::sniff_format(bytes)) {
    case Format::kObj:
      return rectatlas::io::parse_obj(bytes, name);
    case Format::kPly:
      return rectatlas::io::parse_ply(bytes, name);
    case Format::kOff:
      return rectatlas::io::parse_off(bytes, name);
    case Format::kStl:
      return rectatlas::io::parse_stl(bytes, name);
    case Format::kAuto:
      break;
  }
  throw rectatlas::InputError(name, 0, "", "unknown mesh format");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rectatlas::fuzz::run_reader(parse_sniffed, data, size, "fuzz");
}
