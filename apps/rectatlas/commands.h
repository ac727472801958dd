#pragma once
// The subcommands of the rectatlas tool. Each returns the process exit code (DESIGN.md) and may
// throw rectatlas exceptions, which main() turns into one line on stderr and an exit code.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace rectatlas::cli {

struct GlobalOptions {
  bool quiet = false;
};

//! Adds `info` to the app; the returned function runs it once parsing succeeded.
std::function<int()> add_info_command(CLI::App& app, const GlobalOptions& global);
//! Adds `cluster` (Phase I).
std::function<int()> add_cluster_command(CLI::App& app, const GlobalOptions& global);
//! Adds `demo`.
std::function<int()> add_demo_command(CLI::App& app, const GlobalOptions& global);

}  // namespace rectatlas::cli
