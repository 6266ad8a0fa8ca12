#pragma once
// The files a subcommand reads and writes, judged before any work starts: an input that cannot
// be read gets the project's `[file]` diagnostic with the OS reason (exit 2, docs/commands.md: usage);
// an output is opened (as a temporary beside it, lang/output_file.hpp) before the run, so a bad
// path is refused before a long run, and committed after it (a failed write: exit 1).
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "lang/output_file.hpp"

namespace sbs::cli {

/// True when `path` is a readable regular file; otherwise prints
/// "PATH: error: cannot read `PATH`: REASON [file]" to stderr and returns false.
bool check_input_file(const std::string& path);

/// A scenario as given: a path, else a scenario's name ("S1", "s2-to-s3", "e-puck/s1") found
/// by the one search (sim/data_dir.hpp). Unknown names come back unchanged.
std::string resolve_scenario(const std::string& scenario);

/// For a scenario name that is neither a file nor found: a note saying where it was looked for
/// ("note: ... looked for `NAME.toml` in:" and one line a folder), or "" for a path.
std::string scenario_search_note(const std::string& scenario);

/// The folder of a batch's scenarios: `given` when it is a folder, else the scenario folder of
/// that name (`e-puck`) found by the one search; without `given`, the first folder of the
/// search that has s1.toml. "" when there is none.
std::string find_scenario_dir(const std::string& given);

/// Why find_scenario_dir(given) found none, for command `cmd`: "sbs CMD: --scenarios: `X` is
/// not a folder, nor a shipped one; looked for `X/` in:" and each folder, one a line.
std::string scenario_dir_note(const std::string& cmd, const std::string& given);

/// Opens `path` for writing; on failure prints "sbs CMD: cannot write `PATH`: REASON" and
/// returns null.
std::unique_ptr<output_file> open_output(const std::string& cmd, const std::string& path);

/// Commits `f` (flush, close, rename); on failure prints the error and returns false.
bool commit_output(const std::string& cmd, output_file& f);

/// An output flag (a file or a folder to write) into `target`. An empty name is a usage error
/// naming the flag ("--json: needs a file name, got ''"): unchecked, it would write nothing
/// and exit 0; so is `-` (outputs are files; /dev/stdout is standard output). The flag is
/// registered for refuse_overwriting_inputs() (overwrite_guard.hpp).
CLI::Option* add_output_option(CLI::App* cmd, const std::string& flag, std::string& target, const std::string& help,
                               const std::string& type_name = "FILE");

}  // namespace sbs::cli
