#include "batch_manifest.h"

#include <rectatlas/mesh/error.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rectatlas::cli {
namespace fs = std::filesystem;

namespace {

// The error line's prefixes as main() writes them.
constexpr const char* kErrorPrefixes[] = {"rectatlas: error: ", "rectatlas: usage error: "};
constexpr const char* kWarningPrefix = "rectatlas: warning: ";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

std::string failure_message(const std::string& err) {
  const std::vector<std::string> lines = lines_of(err);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    for (const char* prefix : kErrorPrefixes)
      if (it->rfind(prefix, 0) == 0) return it->substr(std::strlen(prefix));
  return lines.empty() ? std::string() : lines.back();
}

std::string warnings_of(const std::string& err) {
  std::string joined;
  for (const std::string& line : lines_of(err))
    if (line.rfind(kWarningPrefix, 0) == 0)
      joined += (joined.empty() ? "" : " | ") + line.substr(std::strlen(kWarningPrefix));
  return joined;
}

std::string status_of(const ChildResult& c) {
  if (c.timed_out) return "timeout";
  if (c.signal != 0) return "crashed";
  switch (c.exit_code) {
    case 0:
      return "ok";
    case 2:
      return "usage";
    case 3:
      return "bad_input";
    case 4:
      return "failed";
    default:
      return "internal";
  }
}

void sync_and_close(int fd, const fs::path& path) {
  const bool ok = fsync(fd) == 0;
  const int err = errno;
  if (close(fd) != 0 || !ok)
    throw Error(fmt::format("{}: cannot sync: {}", path.string(), std::strerror(err)));
}

void write_all(int fd, const std::string& text, const fs::path& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      close(fd);
      throw Error(fmt::format("{}: write failed: {}", path.string(), std::strerror(err)));
    }
    done += static_cast<std::size_t>(n);
  }
}

nlohmann::ordered_json top(const std::vector<BatchRecord>& records, std::vector<std::size_t> order,
                           const char* key, double (*value)(const BatchRecord&)) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < order.size() && k < 5; ++k) {
    const BatchRecord& r = records[order[k]];
    list.push_back({{"output", r.output}, {"input", r.input}, {key, value(r)}});
  }
  return list;
}

}  // namespace

const std::vector<std::string>& batch_statuses() {
  static const std::vector<std::string> statuses = {"ok",       "usage",   "bad_input", "failed",
                                                    "internal", "crashed", "timeout"};
  return statuses;
}

nlohmann::ordered_json to_json(const BatchRecord& r) {
  nlohmann::ordered_json j;
  j["input"] = r.input;
  j["output"] = r.output;
  j["size"] = r.size;
  j["hash"] = r.hash;
  j["status"] = r.status;
  j["exit"] = r.exit;
  j["message"] = r.message;
  j["seconds"] = r.seconds;
  j["metrics"] = r.metrics;
  return j;
}

BatchRecord record_from_json(const nlohmann::json& j) {
  BatchRecord r;
  r.input = j.at("input").get<std::string>();
  r.output = j.at("output").get<std::string>();
  r.size = j.at("size").get<std::uintmax_t>();
  r.hash = j.at("hash").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.exit = j.at("exit").get<int>();
  r.message = j.at("message").get<std::string>();
  r.seconds = j.at("seconds").get<double>();
  // Parsed in order, so that a record read back is written back the same.
  r.metrics = nlohmann::ordered_json::parse(j.at("metrics").dump());
  return r;
}

std::map<std::string, BatchRecord> read_manifest(const fs::path& path) {
  std::map<std::string, BatchRecord> records;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    try {
      BatchRecord r = record_from_json(nlohmann::json::parse(line));
      std::string input = r.input;
      records.insert_or_assign(std::move(input), std::move(r));
    } catch (const nlohmann::json::exception&) {
      // A torn line, written while the run was killed: that input is done again.
    }
  }
  return records;
}

void append_record(const fs::path& manifest, const BatchRecord& r) {
  const int fd = open(manifest.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    throw Error(fmt::format("{}: cannot open: {}", manifest.string(), std::strerror(errno)));
  // One write() of the whole line: the line is torn only if the run dies inside it.
  write_all(fd, to_json(r).dump() + "\n", manifest);
  sync_and_close(fd, manifest);
}

void write_synced(const fs::path& path, const std::string& text) {
  std::string temp = path.string() + ".tmp-XXXXXX";
  const int fd = mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0)
    throw Error(
        fmt::format("{}: cannot create a temporary file: {}", path.string(), std::strerror(errno)));
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  try {
    write_all(fd, text, path);
    sync_and_close(fd, path);
  } catch (...) {
    unlink(temp.c_str());
    throw;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    unlink(temp.c_str());
    throw Error(
        fmt::format("{}: cannot rename the temporary file: {}", path.string(), std::strerror(err)));
  }
  // The rename itself reaches the disk with its folder.
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const int dir = open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    fsync(dir);
    close(dir);
  }
}

void rewrite_manifest(const fs::path& manifest, const std::vector<BatchRecord>& records) {
  std::string text;
  for (const BatchRecord& r : records) text += to_json(r).dump() + "\n";
  write_synced(manifest, text);
}

bool atlas_complete(const fs::path& folder) {
  std::ifstream in(folder / "atlas.json");
  if (!in) return false;
  return !nlohmann::json::parse(in, nullptr, false).is_discarded();
}

nlohmann::ordered_json atlas_metrics(const nlohmann::json& atlas) {
  const nlohmann::json& m = atlas.at("metrics");
  nlohmann::ordered_json out;
  for (const char* key : {"stretch_efficiency", "packing_efficiency", "texture_efficiency",
                          "l2_stretch", "max_stretch"})
    out[key] = m.at(key);
  out["charts"] = atlas.at("charts").size();
  out["width"] = atlas.at("width");
  out["height"] = atlas.at("height");
  out["faces"] = atlas.at("input").at("faces");
  out["vertices"] = atlas.at("input").at("vertices");
  return out;
}

BatchRecord record_from_child(const BatchInput& input, const ChildResult& child,
                              const fs::path& out_dir, double timeout_seconds) {
  BatchRecord r;
  r.input = input.path.string();
  r.output = input.output;
  r.size = input.size;
  r.hash = input.hash;
  r.status = status_of(child);
  r.exit = child.signal != 0 ? -child.signal : child.exit_code;
  r.seconds = child.seconds;
  r.metrics = nullptr;
  if (r.status != "ok") {
    r.message = failure_message(child.stderr_text);
    if (r.message.empty() && r.status == "timeout")
      r.message = fmt::format("killed after the --timeout of {} s", timeout_seconds);
    else if (r.message.empty() && r.status == "crashed")
      r.message = fmt::format("killed by signal {} ({})", child.signal, strsignal(child.signal));
    return r;
  }
  r.message = warnings_of(child.stderr_text);
  try {
    std::ifstream in(out_dir / input.output / "atlas.json");
    r.metrics = atlas_metrics(nlohmann::json::parse(in));
  } catch (const nlohmann::json::exception& e) {
    r.status = "internal";
    r.message = fmt::format("{}/atlas.json: cannot read its metrics: {}", input.output, e.what());
    r.metrics = nullptr;
  }
  return r;
}

nlohmann::ordered_json batch_summary(const std::vector<BatchRecord>& records,
                                     const std::vector<bool>& skipped, double seconds,
                                     bool interrupted) {
  nlohmann::ordered_json counts;
  counts["ok"] = 0;
  counts["skipped"] = 0;
  for (const std::string& s : batch_statuses())
    if (s != "ok") counts[s] = 0;
  std::vector<std::size_t> run_now;
  std::vector<std::size_t> with_te;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const BatchRecord& r = records[k];
    const std::string key = skipped[k] ? "skipped" : r.status;
    counts[key] = counts.value(key, 0) + 1;
    if (!skipped[k]) run_now.push_back(k);
    if (r.status == "ok" && r.metrics.is_object()) with_te.push_back(k);
  }
  // Stable sorts: ties stay in input order, so that the summary is the same whatever --jobs.
  std::stable_sort(run_now.begin(), run_now.end(), [&](std::size_t a, std::size_t b) {
    return records[a].seconds > records[b].seconds;
  });
  const auto te = [](const BatchRecord& r) {
    return r.metrics.at("texture_efficiency").get<double>();
  };
  std::stable_sort(with_te.begin(), with_te.end(),
                   [&](std::size_t a, std::size_t b) { return te(records[a]) < te(records[b]); });
  nlohmann::ordered_json s;
  s["inputs"] = records.size();
  s["counts"] = counts;
  s["seconds"] = seconds;
  s["interrupted"] = interrupted;
  s["slowest"] = top(records, run_now, "seconds", [](const BatchRecord& r) { return r.seconds; });
  s["lowest_texture_efficiency"] = top(records, with_te, "texture_efficiency", te);
  return s;
}

nlohmann::ordered_json finish_batch(const fs::path& manifest, const fs::path& out_dir,
                                    const std::vector<BatchRecord>& records,
                                    const std::vector<bool>& skipped, double seconds,
                                    bool interrupted) {
  rewrite_manifest(manifest, records);
  nlohmann::ordered_json summary = batch_summary(records, skipped, seconds, interrupted);
  write_synced(out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

std::string summary_text(const nlohmann::ordered_json& s) {
  const nlohmann::ordered_json& c = s.at("counts");
  std::string text = fmt::format("{} inputs in {:.1f} s{}: {} ok, {} skipped (done before)",
                                 s.at("inputs").get<std::size_t>(), s.at("seconds").get<double>(),
                                 s.at("interrupted").get<bool>() ? " (interrupted)" : "",
                                 c.at("ok").get<int>(), c.at("skipped").get<int>());
  for (const auto& [status, n] : c.items())
    if (status != "ok" && status != "skipped" && n.get<int>() > 0)
      text += fmt::format(", {} {}", n.get<int>(), status);
  text += "\n";
  const auto line = [&text](const char* title, const nlohmann::ordered_json& list, const char* key,
                            const char* format) {
    if (list.empty()) return;
    text += title;
    for (std::size_t k = 0; k < list.size(); ++k)
      text += fmt::format(fmt::runtime(format), k == 0 ? " " : ", ",
                          list[k].at("output").get<std::string>(), list[k].at(key).get<double>());
    text += "\n";
  };
  line("slowest:", s.at("slowest"), "seconds", "{}{} {:.2f} s");
  line("lowest TE:", s.at("lowest_texture_efficiency"), "texture_efficiency", "{}{} {:.3f}");
  return text;
}

std::string batch_progress_line(std::size_t ok, std::size_t failed, std::size_t remaining,
                                std::size_t finished_now, double seconds) {
  const double per_minute = seconds > 0.0 ? 60.0 * static_cast<double>(finished_now) / seconds : 0;
  const std::string eta =
      per_minute > 0.0 ? fmt::format("{:.0f} s", 60.0 * static_cast<double>(remaining) / per_minute)
                       : std::string("?");
  return fmt::format("done {} / failed {} / remaining {}, {:.1f} meshes/min, ETA {}", ok, failed,
                     remaining, per_minute, eta);
}

}  // namespace rectatlas::cli
