#pragma once
// Runs the rectatlas CLI (RECTATLAS_CLI) through the shell for the end-to-end tests.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace rectatlas::test {

struct CliRun {
  int exit_code = -1;
  std::string output;  //!< what the command printed (see Capture)
};

enum class Capture { kStderr, kBoth };

//! Runs a shell command line and collects what it prints on stdout.
inline CliRun run_shell(const std::string& command) {
  CliRun result;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

//! `args` are appended to the quoted binary path as shell words.
inline CliRun run_cli(const std::string& args, Capture capture = Capture::kBoth) {
  const std::string redirect = capture == Capture::kStderr ? " 2>&1 1>/dev/null" : " 2>&1";
  return run_shell(std::string("'") + RECTATLAS_CLI + "' " + args + redirect);
}

}  // namespace rectatlas::test
