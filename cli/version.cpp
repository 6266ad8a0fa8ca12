// `sbs version`: the version and the commit it was built from, as `sbs --version`.
#include <fmt/core.h>

#include "build_commit.hpp"
#include "command.hpp"
#include "sbs_version.hpp"

namespace {
const sbs::cli::command_registration version_command{"version", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("version", "print the version of sbs");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "The version of sbs and the commit it was built from, as sbs --version prints them.\n"
      "Examples:\n"
      "  sbs version\n"
      "Output:\n"
      "One line, \"sbs VERSION (commit HASH)\"; the commit is \"unknown\" when sbs was not built from a git checkout.");
  cmd->callback([&result] {
    fmt::print("sbs {} (commit {})\n", sbs::version, sbs::build_commit);
    result = sbs::cli::exit_ok;
  });
}};
}  // namespace
