// The `sbs` command: dispatches to the subcommands that registered themselves.
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <vector>

#include <fmt/core.h>

#include "build_commit.hpp"
#include "command.hpp"
#include "help_formatter.hpp"
#include "sbs_version.hpp"

namespace sbs::cli {
namespace {
std::vector<std::pair<std::string, command_setup>>& registry() {
  static std::vector<std::pair<std::string, command_setup>> r;
  return r;
}
}  // namespace

command_registration::command_registration(std::string name, command_setup setup) {
  registry().emplace_back(std::move(name), std::move(setup));
}

}  // namespace sbs::cli

int main(int argc, char** argv) {
  using namespace sbs::cli;
  // Named: the usage line says "sbs run ...", not the path it was started by.
  CLI::App app{"sbs: situated behavior sets for adaptive multirobot box-pushing "
               "(after Yamada and Saito, 2001)", "sbs"};
  app.require_subcommand(1);
  app.formatter(std::make_shared<help_formatter>());  // before the commands: they take it
  app.get_formatter()->label("REQUIRED", "(required)");
  app.set_version_flag("--version", fmt::format("sbs {} (commit {})", sbs::version, sbs::build_commit));
  int result = exit_ok;
  auto& r = registry();
  std::sort(r.begin(), r.end(), [](auto& a, auto& b) { return a.first < b.first; });
  for (auto& [name, setup] : r) setup(app, result);
  // Set after the commands: a subcommand made later would take it as its own footer.
  app.footer("Examples: sbs check rules/yamada-saito.sbs; sbs studio rules/yamada-saito.sbs;\n"
             "sbs run rules/yamada-saito.sbs --scenario s3 --html run.html.\n"
             "Each command: sbs COMMAND --help, man sbs-COMMAND; the language: man 5 sbs.");
  // A positional's help line is its name and what it is ("FILE (required)"), not CLI11's TEXT.
  for (auto* cmd : app.get_subcommands({}))
    for (auto* op : cmd->get_options([](const CLI::Option* o) { return o->get_positional(); })) op->type_name("");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_usage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs: error: {}\n", e.what());
    return exit_failure;
  }
  // Standard output is an output too (json, sarif, tables): a full disk or a closed pipe
  // behind it is an error, not a silent exit 0.
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    fmt::print(stderr, "sbs: error: cannot write standard output: {}\n",
               errno ? std::strerror(errno) : "write error");
    return exit_failure;
  }
  return result;
}
