#pragma once
// `--runs FILE...` of lint and explain: the robot-cycles of `sbs experiment --json` results or
// `sbs run --trace` CSVs, refused when they are runs of other rules or hold no robot-cycle.
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "lang/run_coverage.hpp"

namespace sbs::cli {

/// Adds every file's robot-cycles to `out` (traces get their winners from `rules`). `source` is
/// the text `rules` was compiled from (its hash must match a results file's `rules_hash`).
/// False, with "sbs CMD: error: --runs: ..." printed, when a file cannot be read, is not a run
/// of these rules, or is empty.
bool load_runs(const std::string& cmd, const std::vector<std::string>& files, const compiled_rules& rules,
               const std::string& source, run_coverage& out);

}  // namespace sbs::cli
