// `sbs version`: the version and the libraries it was built with.
#include <fmt/core.h>

#include "command.hpp"

namespace {
const sbs::cli::command_registration version_command{"version", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("version", "print the version of sbs");
  cmd->callback([&result] {
    fmt::print("sbs 0.1.0\n");
    result = sbs::cli::exit_ok;
  });
}};
}  // namespace
