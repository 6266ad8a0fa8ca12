#pragma once
// `--runs FILE...` of lint and explain: the robot-cycles of `sbs experiment --json` results or
// `sbs run --trace` CSVs (or folders of them), refused when they are runs of other rules or
// hold no robot-cycle; the traces also as sequences, for the flapping findings.
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "lang/lint_flapping.hpp"
#include "lang/run_coverage.hpp"

namespace sbs::cli {

/// Adds every file's robot-cycles to `out` (traces get their winners from `rules`); a folder
/// stands for its `.csv` and `.json` files, in name order. With `traces`, every trace CSV is
/// also appended to it, cycle by cycle. `source` is the text `rules` was compiled from (its
/// hash must match a results file's `rules_hash`). False, with "sbs CMD: error: --runs: ..."
/// printed, when a file cannot be read, is not a run of these rules, or is empty, or a folder
/// holds no run.
bool load_runs(const std::string& cmd, const std::vector<std::string>& files, const compiled_rules& rules,
               const std::string& source, run_coverage& out, std::vector<run_trace>* traces = nullptr);

}  // namespace sbs::cli
