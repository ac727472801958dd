#pragma once
// Runs the Khronos glTF validator (tests/validate_gltf.mjs under node) on a file, for the tests
// of the GLB writer and of the CLI. The validator is the npm package gltf-validator, installed
// by scripts/setup.sh into build/tools; the environment variable RECTATLAS_GLTF_VALIDATOR may
// name another copy of the package folder. A test that needs it skips, naming what is missing,
// where gltf_validator_missing() says why it cannot run.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_runner.h"

namespace rectatlas::test {

struct ValidatorRun {
  int exit_code = -1;  //!< 0: no errors, 1: errors, 2: could not validate
  std::string output;  //!< the validator's JSON summary line, or its error
};

inline std::string gltf_validator_path() {
  const char* env = std::getenv("RECTATLAS_GLTF_VALIDATOR");
  return env != nullptr && *env != '\0' ? env : RECTATLAS_GLTF_VALIDATOR;
}

//! Why the validator cannot run here (no node, no validator), for GTEST_SKIP; empty when it can.
inline std::string gltf_validator_missing() {
  if (std::system("command -v node > /dev/null 2>&1") != 0) return "node is not installed";
  const std::string validator = gltf_validator_path();
  if (!std::filesystem::exists(std::filesystem::path(validator) / "package.json"))
    return "the glTF validator is not installed at " + validator +
           " (scripts/setup.sh installs it: npm install --prefix build/tools gltf-validator)";
  return {};
}

//! Validates `file`; where gltf_validator_missing() is not empty, the run fails (exit code not 0).
inline ValidatorRun run_gltf_validator(const std::string& file) {
  const std::string command = std::string("node '") + RECTATLAS_VALIDATE_GLTF_SCRIPT + "' '" +
                              gltf_validator_path() + "' '" + file + "' 2>&1";
  const CliRun shell = run_shell(command);
  ValidatorRun run;
  run.exit_code = shell.exit_code;
  run.output = shell.output;
  return run;
}

}  // namespace rectatlas::test
