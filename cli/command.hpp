#pragma once
// Subcommands register themselves: each cli/<name>.cpp defines one `static command_registration`.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace sbs::cli {

/// Exit codes (docs/commands.md): 0 success; 1 the input has errors or a run failed its task; 2 usage.
enum exit_code : int { exit_ok = 0, exit_failure = 1, exit_usage = 2 };

/// Adds a subcommand to `app`; the subcommand's callback stores its exit code in `result`.
using command_setup = std::function<void(CLI::App& app, int& result)>;

/// Registers a subcommand at static-initialization time.
struct command_registration {
  command_registration(std::string name, command_setup setup);
};

}  // namespace sbs::cli
