#pragma once
// No output may overwrite an input. Each command registers the files its flags name: inputs
// (by the option's name and what they are) and outputs (add_output_option registers them), and
// refuse_overwriting_inputs() compares them once, first thing in the command's callback, before
// any file is read or run: an output that is the same file as an input (the same inode: by
// another name, `./`, a symlink, a hard link; for a file not there yet, the same normalized
// absolute path) or as another output is a usage error (exit 2) naming both flags. A
// scenario's inputs are its file, its includes and the robot model files it names; a folder
// output conflicts only with the files it writes, not with everything that lies in it.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sbs::cli {

/// What an input option's value names.
enum class input_kind {
  file,          ///< the path itself
  scenario,      ///< a scenario file or a shipped one's name: the file, its includes and models
  scenario_dir,  ///< a batch's folder of s1.toml .. s4-to-s3.toml ("": the default folder)
  robot_model,   ///< a --model value: a shipped model's name or a robot model file
};

/// Registers input `name` of `cmd` ("FILE", "--scenario"), read from `target` when checked;
/// `what` names it in messages ("the rule file").
void register_input(const CLI::App* cmd, const std::string& name, const std::string* target, const std::string& what,
                    input_kind kind = input_kind::file);
/// The same for an option that takes several paths (`sbs merge PART...`).
void register_input(const CLI::App* cmd, const std::string& name, const std::vector<std::string>* targets,
                    const std::string& what, input_kind kind = input_kind::file);

/// Registers output flag `flag` of `cmd`, a file read from `target` when checked (add_output_option
/// calls it).
void register_output(const CLI::App* cmd, const std::string& flag, const std::string* target);
/// Registers a folder output: it writes the files, named relative to the folder ("S1.svg",
/// "man1/sbs.1"), that `writes` says yes to. Registered again, the last `writes` counts
/// (add_output_option registers a folder as writing every name).
void register_output_dir(const CLI::App* cmd, const std::string& flag, const std::string* target,
                         std::function<bool(const std::filesystem::path&)> writes);

/// Compares the files registered for `cmd` with their values now. False, with
/// "sbs CMD: error: --trace: `my.sbs` is the rule file FILE; refusing to overwrite an input"
/// (or "... is also the output --svg; ...") printed, when an output is an input or another output.
bool refuse_overwriting_inputs(const CLI::App* cmd);

}  // namespace sbs::cli
