// rectatlas: rectangular multi-chart geometry images from triangle meshes.
//
// Exit codes: 0 success, 1 internal failure, 2 usage error, 3 unreadable or invalid input,
// 4 the input is valid but the method failed on it.

#include <rectatlas/mesh/error.h>
#include <rectatlas/version.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"

namespace {

int fail(int code, const char* what) {
  std::fprintf(stderr, "rectatlas: error: %s\n", what);
  return code;
}

int run(int argc, char** argv) {
  using namespace rectatlas;
  CLI::App app(
      "rectatlas: cut a triangle mesh into rectangular charts with texel-exact borders "
      "and pack them into one atlas (Carr et al., SGP 2006).",
      "rectatlas");
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);
  cli::GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "No progress on stderr")->group("Global");
  app.footer(
      "Exit codes: 0 success, 1 internal failure, 2 usage error, 3 unreadable or invalid "
      "input, 4 the method failed on a valid input.");

  const std::vector<std::pair<std::string, std::function<int()>>> commands = {
      {"info", cli::add_info_command(app, global)},
      {"cluster", cli::add_cluster_command(app, global)},
      {"atlas", cli::add_atlas_command(app, global)},
      {"demo", cli::add_demo_command(app, global)},
      {"reaction-diffusion", cli::add_reaction_diffusion_command(app, global)},
      {"geodesics", cli::add_geodesics_command(app, global)},
      {"quad-mesh", cli::add_quad_mesh_command(app, global)},
      {"smooth", cli::add_smooth_command(app, global)},
      {"fluid", cli::add_fluid_command(app, global)},
      {"batch", cli::add_batch_command(app, global)},
  };
  // Also after the command's name: `rectatlas atlas m.obj -o d -q` as well as `rectatlas -q atlas`.
  for (CLI::App* sub : app.get_subcommands({}))
    sub->add_flag("-q,--quiet", global.quiet, "No progress on stderr")->group("Global");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::printf("rectatlas %s\n", kVersion);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "rectatlas: usage error: %s (see 'rectatlas --help')\n", e.what());
    return 2;
  }

  try {
    for (const auto& [name, run] : commands)
      if (app.got_subcommand(name)) return run();
    return fail(1, "no command ran");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "rectatlas: usage error: %s\n", e.what());
    return 2;
  } catch (const InputError& e) {
    return fail(3, e.what());
  } catch (const MethodError& e) {
    return fail(4, e.what());
  } catch (const std::bad_alloc&) {
    return fail(1, "out of memory");
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
}

}  // namespace

// What escapes run() (setting the command line up, printing its help) is an internal failure.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    return fail(1, e.what());
  } catch (...) {
    return fail(1, "unknown internal failure");
  }
}
