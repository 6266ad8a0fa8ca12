#pragma once
// --physics KEY=VALUE, repeatable: sets a [physics] key in every scenario of a run or batch
// (sim/scenario.hpp, apply_physics_overrides). A bad key or value is a usage error (exit 2)
// naming the flag and the key, found before any run.
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/scenario.hpp"

namespace sbs::cli {

/// Adds --physics to `cmd`; each occurrence is checked against the default physics and
/// appended to `target` in order (a later one wins for the same key).
CLI::Option* add_physics_option(CLI::App* cmd, std::vector<sim::physics_override>& target);

}  // namespace sbs::cli
