#pragma once
// --physics KEY=VALUE, repeatable: sets a [physics] key in every scenario of a run or batch
// (sim/scenario.hpp, apply_physics_overrides). A bad key or value is a usage error (exit 2)
// naming the flag and the key, found before any run.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lang/compile.hpp"
#include "sim/scenario.hpp"

namespace sbs::cli {

/// Adds --physics to `cmd`; each occurrence is checked against the default physics and
/// appended to `target` in order (a later one wins for the same key).
CLI::Option* add_physics_option(CLI::App* cmd, std::vector<sim::physics_override>& target);

/// The overrides on the scenarios a command will run (`scenario_files`, loaded as they are),
/// for `rules`, before any run: false, with "sbs CMD: error: --physics K=V: ..." printed, when a
/// key refuses its value in one of them (a step that does not divide its control cycle), or
/// when the values make a scenario's control cycle differ from the rules' cycle (a usage
/// error, exit 2, as a value out of range). A scenario that does not load is the run's to report.
bool physics_fits(const std::string& cmd, const std::vector<std::string>& scenario_files,
                  const std::vector<sim::physics_override>& overrides, const compiled_rules& rules);

/// The scenario files of a batch in `dir`: the situations' and, with `transitions`, the changes
/// between them (lab/experiment.hpp's names).
std::vector<std::string> batch_scenario_files(const std::string& dir, const std::vector<std::string>& situations,
                                              bool transitions);

}  // namespace sbs::cli
