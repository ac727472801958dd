// libFuzzer target for io::parse_off (+ mesh::repair).

#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rectatlas::fuzz::run_reader(rectatlas::io::parse_off, data, size, "fuzz.off");
}
