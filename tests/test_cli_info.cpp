// `rectatlas info`: what --strict's help says.

#include <gtest/gtest.h>

#include <string>

#include "cli_runner.h"

namespace rectatlas {
namespace {

using test::CliRun;
using test::run_cli;

// --strict used to be described as rejecting only non-manifold input; it rejects every change
// to the surface (RepairOptions::strict) and still triangulates, welds and drops unreferenced
// vertices.
TEST(CliInfo, StrictHelpNamesWhatItRejectsAndAllows) {
  for (const char* command : {"info", "cluster", "atlas"}) {
    SCOPED_TRACE(command);
    const CliRun run = run_cli(std::string(command) + " --help");
    EXPECT_EQ(run.exit_code, 0);
    const std::size_t strict = run.output.find("--strict");
    ASSERT_NE(strict, std::string::npos) << run.output;
    const std::string help =
        run.output.substr(strict, run.output.find("\n  --weld", strict) - strict);
    for (const char* word :
         {"removed faces", "repeated vertex", "zero area", "duplicate", "fan", "non-manifold",
          "re-orientation", "triangulating polygons", "unreferenced vertices"})
      EXPECT_NE(help.find(word), std::string::npos) << word << " in: " << help;
  }
}

}  // namespace
}  // namespace rectatlas
