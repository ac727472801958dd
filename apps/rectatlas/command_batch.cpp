// `rectatlas batch`: `rectatlas atlas` over many meshes, each in a child process of this binary,
// with a crash-safe, resumable manifest (batch_manifest.h) and a summary.

#include <rectatlas/mesh/error.h>
#include <rectatlas/mesh/stopwatch.h>

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "batch_inputs.h"
#include "batch_manifest.h"
#include "batch_pool.h"
#include "commands.h"
#include "progress.h"

namespace rectatlas::cli {
namespace {

namespace fs = std::filesystem;

// The one global the SIGINT handler may set.
volatile std::sig_atomic_t interrupted_flag = 0;

extern "C" void on_interrupt(int /*signal*/) { interrupted_flag = 1; }

// SIGINT sets interrupted_flag while this lives; the previous handler comes back after.
class InterruptGuard {
 public:
  InterruptGuard() {
    interrupted_flag = 0;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  ~InterruptGuard() { sigaction(SIGINT, &previous_, nullptr); }

 private:
  struct sigaction previous_ {};
};

struct BatchOptions {
  std::vector<std::string> inputs;
  std::string out_dir;
  int jobs = 1;
  double timeout = 0.0;
  std::string manifest;
  bool plan = false;
  std::string name;
  // Parsed only to check them as `atlas` would: the children get them as they were given.
  AtlasOptions atlas;
  mesh::RepairOptions repair;
  std::vector<const CLI::Option*> atlas_options;
  const CLI::Option* threads = nullptr;
};

// The atlas options the user gave, as command-line words again, in the order they were added.
std::vector<std::string> passed_through(const BatchOptions& opt) {
  std::vector<std::string> words;
  for (const CLI::Option* o : opt.atlas_options) {
    if (o->count() == 0) continue;
    const std::string name =
        o->get_lnames().empty() ? "-" + o->get_snames().front() : "--" + o->get_lnames().front();
    if (o->get_expected_max() == 0) {  // a flag
      for (std::size_t k = 0; k < o->count(); ++k) words.push_back(name);
      continue;
    }
    for (const std::string& value : o->results()) {
      words.push_back(name);
      words.push_back(value);
    }
  }
  return words;
}

struct Plan {
  std::vector<BatchInput> inputs;
  std::vector<bool> skip;
  std::map<std::string, BatchRecord> old;
};

Plan make_plan(const BatchOptions& opt, const fs::path& out_dir, const fs::path& manifest) {
  Plan plan;
  const std::vector<fs::path> paths = collect_inputs(opt.inputs);
  if (!opt.name.empty() && paths.size() != 1)
    throw UsageError(
        fmt::format("--name takes exactly one input, the inputs name {} files", paths.size()));
  const std::vector<std::string> names =
      opt.name.empty() ? output_names(paths) : std::vector<std::string>{opt.name};
  plan.old = read_manifest(manifest);
  for (std::size_t k = 0; k < paths.size(); ++k) {
    BatchInput in;
    in.path = paths[k];
    in.output = names[k];
    hash_file(in.path, in.hash, in.size);
    const auto it = plan.old.find(in.path.string());
    plan.skip.push_back(it != plan.old.end() && it->second.status == "ok" && !in.hash.empty() &&
                        it->second.hash == in.hash && it->second.output == in.output &&
                        atlas_complete(out_dir / in.output));
    plan.inputs.push_back(std::move(in));
  }
  return plan;
}

int print_plan(const Plan& plan, const std::vector<std::string>& options) {
  for (std::size_t k = 0; k < plan.inputs.size(); ++k) {
    const BatchInput& in = plan.inputs[k];
    nlohmann::ordered_json j;
    j["input"] = in.path.string();
    j["output"] = in.output;
    j["size"] = in.size;
    j["hash"] = in.hash;
    j["skip"] = static_cast<bool>(plan.skip[k]);
    j["options"] = options;
    std::printf("%s\n", j.dump().c_str());
  }
  return 0;
}

int run_batch(const BatchOptions& opt, const GlobalOptions& global) {
  const mesh::Stopwatch start;
  if (!opt.name.empty()) check_output_name(opt.name);
  const fs::path out_dir = fs::absolute(opt.out_dir).lexically_normal();
  const fs::path manifest = opt.manifest.empty() ? out_dir / "manifest.jsonl"
                                                 : fs::absolute(opt.manifest).lexically_normal();
  Plan plan = make_plan(opt, out_dir, manifest);
  if (opt.plan) return print_plan(plan, passed_through(opt));

  std::error_code ec;
  for (const fs::path& dir : {out_dir, manifest.parent_path()})
    if (fs::create_directories(dir, ec); ec || !fs::is_directory(dir))
      throw UsageError(fmt::format("{}: cannot make the folder{}", dir.string(),
                                   ec ? ": " + ec.message() : std::string()));

  const std::size_t n = plan.inputs.size();
  std::vector<std::optional<BatchRecord>> records(n);
  std::vector<BatchRecord> kept;
  for (std::size_t k = 0; k < n; ++k)
    if (plan.skip[k]) kept.push_back(*(records[k] = plan.old.at(plan.inputs[k].path.string())));
  rewrite_manifest(manifest, kept);

  const unsigned hardware = std::max(1U, std::thread::hardware_concurrency());
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(hardware);
  const std::vector<std::string> extra = passed_through(opt);
  // Executed through /proc/self/exe (this very binary even if its file is replaced meanwhile),
  // named by its path for ps and the children's messages.
  std::error_code link_error;
  const fs::path self = fs::read_symlink("/proc/self/exe", link_error);
  const std::string argv0 = link_error ? std::string("rectatlas") : self.string();
  std::vector<std::vector<std::string>> argvs;
  std::vector<std::size_t> job_input;
  for (std::size_t k = 0; k < n; ++k) {
    if (plan.skip[k]) continue;
    std::vector<std::string> args = {argv0,
                                     "atlas",
                                     plan.inputs[k].path.string(),
                                     "-o",
                                     (out_dir / plan.inputs[k].output).string(),
                                     "--overwrite",
                                     "-q"};
    if (opt.threads->count() == 0) {
      args.emplace_back("--threads");
      args.push_back(std::to_string(std::max(1, static_cast<int>(hardware) / jobs)));
    }
    args.insert(args.end(), extra.begin(), extra.end());
    argvs.push_back(std::move(args));
    job_input.push_back(k);
  }

  Progress progress(global.quiet);
  std::size_t ok = kept.size();
  std::size_t failed = 0;
  std::size_t finished_now = 0;
  const mesh::Stopwatch run_time;
  const auto show = [&] {
    progress.show(
        batch_progress_line(ok, failed, n - ok - failed, finished_now, run_time.seconds()));
  };
  PoolCallbacks callbacks;
  callbacks.done = [&](std::size_t job, const ChildResult& child) {
    const std::size_t k = job_input[job];
    BatchRecord r = record_from_child(plan.inputs[k], child, out_dir, opt.timeout);
    append_record(manifest, r);
    ++finished_now;
    ++(r.status == "ok" ? ok : failed);
    records[k] = std::move(r);
  };
  callbacks.tick = show;
  bool interrupted = false;
  {
    const InterruptGuard guard;
    show();
    interrupted =
        !run_children("/proc/self/exe", argvs, jobs, opt.timeout, &interrupted_flag, callbacks);
  }
  progress.done();

  std::vector<BatchRecord> all;
  std::vector<bool> skipped;
  for (std::size_t k = 0; k < n; ++k) {
    if (!records[k]) continue;  // interrupted before it ended: done again next time
    all.push_back(*records[k]);
    skipped.push_back(plan.skip[k]);
  }
  const nlohmann::ordered_json summary =
      finish_batch(manifest, out_dir, all, skipped, start.seconds(), interrupted);
  std::fputs(summary_text(summary).c_str(), stdout);
  if (interrupted) return 130;
  return failed > 0 ? 4 : 0;
}

}  // namespace

std::function<int()> add_batch_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<BatchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Run `atlas` over many meshes, each in its own process: OUT/<name>/ per mesh, a resumable "
      "OUT/manifest.jsonl and OUT/summary.json (exit 4 when any mesh failed)");
  cmd->add_option("inputs", opt->inputs,
                  "Mesh files, folders (searched recursively) or lists of paths (.txt, .lst)")
      ->required();
  cmd->add_option("-o,--out", opt->out_dir, "Output folder")->required();
  cmd->add_option("--jobs", opt->jobs, "Meshes made at once, 0 for all cores")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--timeout", opt->timeout,
                  "Kill a mesh's process after this many seconds (status timeout), 0 for never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--manifest", opt->manifest, "The manifest (default OUT/manifest.jsonl)");
  cmd->add_flag("--plan", opt->plan,
                "Print the inputs, their output names, hashes and whether they are done, one "
                "JSON line each, and run nothing");
  cmd->add_option("--name", opt->name, "With one input: its output folder's name");
  const std::vector<CLI::Option*> before = cmd->get_options();
  add_atlas_options(*cmd, opt->atlas);
  add_refine_option(*cmd, opt->atlas.refine, "auto: as `rectatlas atlas --refine auto`");
  add_repair_options(*cmd, opt->repair);
  for (const CLI::Option* o : cmd->get_options())
    if (std::find(before.begin(), before.end(), o) == before.end()) {
      opt->atlas_options.push_back(o);
      if (o->check_lname("threads")) opt->threads = o;
    }
  return [opt, &global] { return run_batch(*opt, global); };
}

}  // namespace rectatlas::cli
