#pragma once
// The records of `rectatlas batch`: one JSON object a line in its manifest (manifest.jsonl), one
// line per input, appended and synced as each mesh ends, so that a killed run leaves complete
// lines; and the run's summary.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "batch_inputs.h"
#include "batch_pool.h"

namespace rectatlas::cli {

//! One input's line of the manifest (its fields in this order).
// NOLINTNEXTLINE(bugprone-exception-escape): nlohmann::json's noexcept move checks an invariant
struct BatchRecord {
  std::string input;               //!< the absolute path
  std::string output;              //!< the folder's name under the batch's output folder
  std::uintmax_t size = 0;         //!< bytes
  std::string hash;                //!< "fnv1a64:<16 hex>" (hash_file())
  std::string status;              //!< ok, usage, bad_input, failed, internal, crashed, timeout
  int exit = 0;                    //!< the child's exit code, or minus the signal that killed it
  std::string message;             //!< the error, or for ok the warnings joined by " | "
  double seconds = 0.0;            //!< the child's wall time
  nlohmann::ordered_json metrics;  //!< null unless ok (atlas_metrics())
};

//! The statuses, in the summary's order.
const std::vector<std::string>& batch_statuses();

nlohmann::ordered_json to_json(const BatchRecord& r);
//! \throws nlohmann::json::exception when a field is missing or of the wrong type.
BatchRecord record_from_json(const nlohmann::json& j);

//! The records of a manifest, the last one of each input; a line that does not parse (the torn
//! last line of a killed run) is left out. A missing file has none.
std::map<std::string, BatchRecord> read_manifest(const std::filesystem::path& path);

//! Appends `r` as one line and syncs it to the disk. \throws Error when it cannot be written.
void append_record(const std::filesystem::path& manifest, const BatchRecord& r);

//! Replaces the manifest with `records`, one a line, through a synced temporary file renamed
//! over it. \throws Error when it cannot be written.
void rewrite_manifest(const std::filesystem::path& manifest,
                      const std::vector<BatchRecord>& records);
//! Writes `text` through a synced temporary file renamed over `path`.
void write_synced(const std::filesystem::path& path, const std::string& text);

//! Whether a folder holds a finished atlas: its atlas.json exists and parses.
bool atlas_complete(const std::filesystem::path& folder);

//! The record of a child's end for `input`, whose outputs went to `out_dir / input.output`.
BatchRecord record_from_child(const BatchInput& input, const ChildResult& child,
                              const std::filesystem::path& out_dir, double timeout_seconds);

//! A finished atlas's figures (stretch, packing and texture efficiency, L2 and max stretch,
//! charts, width and height, and the input's faces and vertices), from its atlas.json.
//! \throws nlohmann::json::exception when atlas.json lacks them.
nlohmann::ordered_json atlas_metrics(const nlohmann::json& atlas);

//! The run's summary: the inputs, the count of each status (ok counting those made now, skipped
//! those done before), the seconds of the run, the five slowest records and the five of lowest
//! texture efficiency. `skipped[k]` says whether records[k] was done before.
nlohmann::ordered_json batch_summary(const std::vector<BatchRecord>& records,
                                     const std::vector<bool>& skipped, double seconds,
                                     bool interrupted);
//! The end of a run: the manifest rewritten with `records` (input order) and the summary
//! written to out_dir/summary.json; returns the summary. \throws Error when a file cannot be
//! written.
nlohmann::ordered_json finish_batch(const std::filesystem::path& manifest,
                                    const std::filesystem::path& out_dir,
                                    const std::vector<BatchRecord>& records,
                                    const std::vector<bool>& skipped, double seconds,
                                    bool interrupted);
//! The summary as lines for stdout.
std::string summary_text(const nlohmann::ordered_json& summary);
//! The progress line of a run: the meshes ok, failed and remaining, and the rate and time left
//! from the `finished_now` meshes made in `seconds`.
std::string batch_progress_line(std::size_t ok, std::size_t failed, std::size_t remaining,
                                std::size_t finished_now, double seconds);

}  // namespace rectatlas::cli
