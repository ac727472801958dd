#pragma once
// Shared body of the reader fuzz targets: parse, then repair what parsed. Only rectatlas::Error
// may escape the library; anything else (a crash, a sanitizer report, another exception, a
// timeout, memory beyond -rss_limit_mb, a repaired mesh that breaks the half-edge invariants) is
// a finding.

#include <rectatlas/io/read.h>
#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/repair.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace rectatlas::fuzz {

template <class Parse>
int run_reader(Parse parse, const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const PolygonSoup soup = parse(bytes, name);
    mesh::RepairOptions options;
    options.source = name;
    const mesh::RepairResult result = mesh::repair(soup, options);
    // What repair returns is a valid half-edge mesh; anything else is a finding.
    if (!result.mesh.check_invariants().empty()) std::abort();
  } catch (const Error&) {
    // Rejecting bad input with a message is the expected outcome.
  }
  return 0;
}

}  // namespace rectatlas::fuzz
