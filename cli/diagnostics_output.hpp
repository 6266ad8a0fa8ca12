#pragma once
// Shared by the subcommands that compile a file: compile it, print its diagnostics to
// standard error GCC style (cli.md), say whether it compiled.
#include <optional>
#include <string>

#include "lang/compile.hpp"

namespace sbs::cli {

/// Compiles `path`, printing every diagnostic to stderr. The rules when there was no error.
std::optional<compiled_rules> compile_and_report(const std::string& path);

/// Prints diagnostics (with source lines from `text`) to stderr.
void report(const diagnostics& ds, const std::string& text);

}  // namespace sbs::cli
