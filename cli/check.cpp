// `sbs check FILE...`: parse and compile each file; print every diagnostic; nothing else.
#include "command.hpp"
#include "diagnostics_output.hpp"

namespace {
const sbs::cli::command_registration check_command{"check", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("check", "parse and compile .sbs files; print diagnostics");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("FILE", *files, ".sbs files")->required()->check(CLI::ExistingFile);
  cmd->callback([&result, files] {
    bool ok = true;
    for (auto& f : *files) ok = sbs::cli::compile_and_report(f).has_value() && ok;
    result = ok ? sbs::cli::exit_ok : sbs::cli::exit_failure;
  });
}};
}  // namespace
