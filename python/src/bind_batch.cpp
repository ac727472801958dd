// The batch manifest and summary of `rectatlas batch` (apps/rectatlas/batch_manifest.h), for
// the Dask driver (rectatlas/batch.py): records cross as the manifest's JSON lines, so that the
// driver writes exactly the files a local run writes.

#include <pybind11/stl.h>

#include <map>
#include <string>
#include <vector>

#include "batch_manifest.h"
#include "bindings.h"

namespace rectatlas::python {
namespace {

std::vector<cli::BatchRecord> records_of(const std::vector<std::string>& lines) {
  std::vector<cli::BatchRecord> records;
  records.reserve(lines.size());
  for (const std::string& line : lines)
    records.push_back(cli::record_from_json(nlohmann::json::parse(line)));
  return records;
}

}  // namespace

void bind_batch(py::module_& m) {
  m.def(
      "_batch_read_manifest",
      [](const std::string& path) {
        std::map<std::string, std::string> lines;
        for (const auto& [input, record] : cli::read_manifest(path))
          lines[input] = cli::to_json(record).dump();
        return lines;
      },
      py::arg("path"), "The last record of each input of a manifest, as its JSON line.");
  m.def(
      "_batch_append_record",
      [](const std::string& path, const std::string& record) {
        cli::append_record(path, cli::record_from_json(nlohmann::json::parse(record)));
      },
      py::arg("path"), py::arg("record"), "Appends one record and syncs it.");
  m.def(
      "_batch_rewrite_manifest",
      [](const std::string& path, const std::vector<std::string>& records) {
        cli::rewrite_manifest(path, records_of(records));
      },
      py::arg("path"), py::arg("records"), "Replaces a manifest with these records.");
  m.def(
      "_batch_finish",
      [](const std::string& manifest, const std::string& out_dir,
         const std::vector<std::string>& records, const std::vector<bool>& skipped, double seconds,
         bool interrupted) {
        return cli::finish_batch(manifest, out_dir, records_of(records), skipped, seconds,
                                 interrupted)
            .dump();
      },
      py::arg("manifest"), py::arg("out_dir"), py::arg("records"), py::arg("skipped"),
      py::arg("seconds"), py::arg("interrupted"),
      "The manifest rewritten and OUT/summary.json written as `rectatlas batch` ends; the "
      "summary as JSON.");
  m.def(
      "_batch_summary_text",
      [](const std::string& summary) {
        return cli::summary_text(nlohmann::ordered_json::parse(summary));
      },
      py::arg("summary"), "The summary's lines on stdout.");
  m.def("_batch_progress_line", &cli::batch_progress_line, py::arg("ok"), py::arg("failed"),
        py::arg("remaining"), py::arg("finished_now"), py::arg("seconds"),
        "The progress line of `rectatlas batch`.");
}

}  // namespace rectatlas::python
