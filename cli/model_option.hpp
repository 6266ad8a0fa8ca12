#pragma once
// `--model NAME|FILE` (check, lint, table, run --robot, emulate): the robot model NAME found by
// the one search (sim/data_dir.hpp: robots/NAME.toml, else a built-in model) or a TOML file
// (runtime/robot_model_file.hpp).
#include <optional>
#include <string>
#include <vector>

#include "runtime/robot_model.hpp"

namespace sbs::cli {

/// The model `value` names, for command `cmd` ("run", "emulate"). On failure prints why to
/// stderr and returns nullopt with `code`: exit_usage when no such model ("sbs CMD: --model:
/// no robot model 'X' ...; looked for `X.toml` in:" and each folder) or an unreadable file
/// (`FILE: error: cannot read ... [file]`), exit_failure when the file has errors
/// (`FILE:LINE:COL: key 'K': ...`).
std::optional<robot_model> load_model_option(const char* cmd, const std::string& value, int& code);

/// Every robot model known by name (each robots/*.toml of the search's folders and the built-in
/// e-puck and khepera, by name, the first folder's when two have it), what `sbs check` tries
/// without --model. A file that does not load is printed and skipped, and `code` set to
/// exit_failure.
std::vector<robot_model> shipped_models(int& code);

}  // namespace sbs::cli
