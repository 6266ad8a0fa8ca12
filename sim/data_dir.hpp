#pragma once
// Where sbs finds a scenario, a rule file or a robot model by name: one search, in one order,
// for every command and for a scenario's `model = "NAME"` (docs/commands.md, "Scenarios and robot models by name"):
//   1. for a scenario's model: robots/ in the scenario's folder and in each folder above it;
//   2. for scenarios: $SBS_SCENARIOS;
//   3. $SBS_DATA_DIR (scenarios/, rules/, robots/);
//   4. the prefix sbs is installed in (PREFIX/bin/sbs -> PREFIX/share/sbs/);
//   5. the clone sbs was built from (sim/scenarios/, rules/, robots/), while it exists;
//   6. the prefix configured at build time (share/sbs/), then Debian's /usr/share/sbs;
//   7. for robot models: khepera and e-puck, robots/*.toml compiled into sbs.
// A name not found is reported with every folder looked in, in this order.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/robot_model.hpp"

namespace sbs::sim {

/// What is looked up by name.
enum class data_kind { scenarios, rules, robots };

/// One folder of the search and why it is in it ("$SBS_DATA_DIR", "the clone sbs was built from").
struct data_folder {
  std::filesystem::path dir;
  std::string why;
};

/// The folders searched for `kind`, in order (steps 2 to 6 above; `scenario_dir` non-empty
/// adds step 1 for robots). Folders that do not exist are kept: a not-found message names them.
/// The environment is read at each call.
std::vector<data_folder> data_folders(data_kind kind, const std::filesystem::path& scenario_dir = {});

/// A file by name among `folders`: `s3`, `e-puck/s1`, `yamada-saito`, `khepera` ->
/// DIR/NAME.EXT of the first folder that has it (EXT may be given; a scenario's name may be in
/// capitals, `S1`). Empty for an empty, absolute or `..` name, or when no folder has it.
std::filesystem::path find_data_file(const std::vector<data_folder>& folders, const std::string& name, data_kind kind);

/// A subfolder by name (`e-puck`, `eight-robots`): the first DIR/NAME among `folders`; empty if none.
std::filesystem::path find_data_subfolder(const std::vector<data_folder>& folders, const std::string& name);

/// A robot model compiled into sbs: robots/NAME.toml's text as it was at build time.
struct built_in_model {
  std::string_view name;  ///< "khepera", "e-puck"
  std::string_view text;  ///< the TOML file
};

/// The models compiled into sbs (the search's last step), by name.
const std::vector<built_in_model>& built_in_models();

/// The robot model `name` names: robots/NAME.toml of the first folder of
/// data_folders(robots, scenario_dir), else a built-in model; nullopt when neither has it.
/// Throws robot_model_error (FILE:LINE:COL: key ...) when the file found has errors.
std::optional<robot_model> find_robot_model(const std::string& name, const std::filesystem::path& scenario_dir = {});

/// Where a name was looked for, for a not-found message: "looked for `FILE` in:" and one line a
/// folder, in order ("  `DIR` (WHY)", "; no such folder" when it is missing), and for robot
/// models a last line naming the built-in ones. No final newline.
std::string looked_in(const std::vector<data_folder>& folders, const std::string& file, data_kind kind);

}  // namespace sbs::sim
