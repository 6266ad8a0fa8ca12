#pragma once
// What a sweep says (lab/sweep.hpp): per point, file and situation the success rate with its
// Wilson interval and the median time to success, and for a file after the first the paired
// difference from the first with Newcombe's interval and the exact McNemar p (as sbs compare).
// As a text table (stdout of sbs sweep and of sbs merge of its parts), as CSV (one row per
// point x file x situation) and as JSON, which also carries every run so that shards merge
// into exactly the unsharded sweep.
#include <string>

#include "lab/sweep.hpp"

namespace sbs::sim {

/// The text table.
std::string format_sweep(const sweep_data& d);

/// The JSON document (docs/experiments.md "Sweeps"), pretty-printed: the grid, the files with
/// their rules_hash, the seeds, the physics at each point, the statistics and every run.
std::string sweep_json(const sweep_data& d);

/// One CSV row per point x file x situation (RFC 4180, a header line): the point, each varied
/// key's value as `physics.KEY`, the file, its rules_hash, the situation, trials, successes,
/// rate, Wilson interval, median time to success; for a file after the first the paired counts,
/// difference, Newcombe interval and McNemar p against the first (empty for the first).
std::string sweep_csv(const sweep_data& d);

/// True when `text` is a JSON object written by sweep_json (it has a "sweep" key).
bool is_sweep_json(const std::string& text);

/// Reads a document written by sweep_json; `file` names it in errors (experiment_error).
sweep_data parse_sweep_json(const std::string& text, const std::string& file);

}  // namespace sbs::sim
