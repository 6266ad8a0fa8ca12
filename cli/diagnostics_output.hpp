#pragma once
// Shared by the subcommands that compile a file: compile it, print its diagnostics to
// standard error GCC style (docs/commands.md), say whether it compiled.
#include <optional>
#include <string>

#include "lang/compile.hpp"

namespace sbs::cli {

/// Compiles `path`, printing every diagnostic to stderr. The rules when there was no error;
/// otherwise `*code` (when given) is exit_usage if the file could not be read (docs/commands.md: a
/// missing file is wrong usage) and exit_failure if it has errors.
/// `source`, when given, receives the very text compiled (its hash is the batch's provenance).
std::optional<compiled_rules> compile_and_report(const std::string& path, int* code = nullptr,
                                                 std::string* source = nullptr);

/// Prints diagnostics (with source lines from `text`) to stderr.
void report(const diagnostics& ds, const std::string& text);

}  // namespace sbs::cli
