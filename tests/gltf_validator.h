#pragma once
// Runs the Khronos glTF validator (tests/validate_gltf.mjs under node) on a file, for the tests
// of the GLB writer and of the CLI. The validator is the npm package gltf-validator, installed
// by scripts/setup.sh into build/tools; the environment variable RECTATLAS_GLTF_VALIDATOR may
// name another copy of the package folder.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.h"

namespace rectatlas::test {

struct ValidatorRun {
  std::string skipped;  //!< why it did not run (no node, no validator); empty when it ran
  int exit_code = -1;   //!< 0: no errors, 1: errors, 2: could not validate
  std::string output;   //!< the validator's JSON summary line, or its error
};

inline ValidatorRun run_gltf_validator(const std::string& file) {
  ValidatorRun run;
  const char* env = std::getenv("RECTATLAS_GLTF_VALIDATOR");
  const std::string validator = env != nullptr && *env != '\0' ? env : RECTATLAS_GLTF_VALIDATOR;
  if (std::system("command -v node > /dev/null 2>&1") != 0) {
    run.skipped = "node is not installed";
    return run;
  }
  if (!std::filesystem::exists(std::filesystem::path(validator) / "package.json")) {
    run.skipped = "the glTF validator is not installed at " + validator +
                  " (scripts/setup.sh installs it: npm install --prefix build/tools "
                  "gltf-validator)";
    return run;
  }
  const std::string command = std::string("node '") + RECTATLAS_VALIDATE_GLTF_SCRIPT + "' '" +
                              validator + "' '" + file + "' 2>&1";
  const CliRun shell = run_shell(command);
  run.exit_code = shell.exit_code;
  run.output = shell.output;
  return run;
}

}  // namespace rectatlas::test
