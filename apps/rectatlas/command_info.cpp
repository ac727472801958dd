#include <rectatlas/io/read.h>

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "mesh_report.h"
#include "progress.h"

namespace rectatlas::cli {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  mesh::RepairOptions repair;
};

const char* format_name(io::Format f) {
  switch (f) {
    case io::Format::kObj:
      return "obj";
    case io::Format::kPly:
      return "ply";
    case io::Format::kOff:
      return "off";
    case io::Format::kStl:
      return "stl";
    case io::Format::kAuto:
      return "auto";
  }
  return "auto";
}

int run_info(const InfoOptions& opt, const GlobalOptions& global) {
  Progress progress(global.quiet);
  nlohmann::json seconds;
  progress.stage("reading " + opt.file);
  const PolygonSoup soup = io::read_soup(opt.file);
  seconds["read"] = progress.stage("repairing");
  mesh::RepairOptions repair = opt.repair;
  repair.source = opt.file;
  const mesh::RepairResult result = mesh::repair(soup, repair);
  seconds["repair"] = progress.stage("measuring");
  nlohmann::json report = mesh_report(result.mesh, &result.report);
  seconds["measure"] = progress.done();
  report["file"] = opt.file;
  report["format"] = format_name(io::format_from_extension(opt.file));
  std::error_code ec;
  report["bytes"] = std::filesystem::file_size(opt.file, ec);
  report["seconds"] = seconds;
  const std::string text = opt.json ? report.dump(2) + "\n" : format_report(report);
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace

std::function<int()> add_info_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Read, validate and repair a mesh (OBJ, PLY, OFF, STL) and print its statistics");
  cmd->add_option("file", opt->file, "Mesh file")->required();
  cmd->add_flag("--json", opt->json, "Print the report as JSON");
  add_repair_options(*cmd, opt->repair);
  return [opt, &global] { return run_info(*opt, global); };
}

}  // namespace rectatlas::cli
