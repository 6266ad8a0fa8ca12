#pragma once
// Reading scenario files into a scenario, key by key over what it holds (sim/scenario_reader.cpp);
// the checks across keys and files come after (sim/scenario.cpp). Internal to sim/.
#include <filesystem>
#include <string>
#include <toml++/toml.h>

#include "sim/scenario.hpp"

namespace sbs::sim {

/// The text of the scenario file at `path`; throws scenario_unreadable when it cannot be read.
std::string read_scenario_file(const std::string& path);
/// Reads `text`, the scenario file `file` in folder `dir` (its `include`, `model` paths and
/// robots/ are found from there), into `s` over what it holds; `depth` counts the includes.
void read_scenario_text(const std::string& text, const std::string& file, const std::filesystem::path& dir,
                        scenario& s, int depth);
/// Reads a [physics] table that a flag gives into `s`; the messages name `flag`, no line:col.
void read_physics_flag(const toml::table& t, const std::string& flag, scenario& s);

}  // namespace sbs::sim
