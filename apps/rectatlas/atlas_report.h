#pragma once
// atlas.json (the output contract, docs/atlas.md) from the results of the atlas pipeline.

#include <nlohmann/json.hpp>

#include "commands.h"

namespace rectatlas::cli {

//! Everything in atlas.json but "seconds", "memory" and "input", which the caller adds.
nlohmann::json atlas_json(const chart::ChartSet& charts, const atlas::Atlas& atlas,
                          const atlas::Metrics& metrics, const AtlasOptions& options);

//! The process's peak resident memory so far, in MiB (atlas.json's "memory").
double peak_rss_mb();

}  // namespace rectatlas::cli
