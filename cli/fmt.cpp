// `sbs fmt FILE... [--check]`: rewrite files in the canonical layout, keeping comments.
// --check writes nothing, names the files that would change and exits 1 if any would.
#include <fmt/core.h>

#include <fstream>

#include "command.hpp"
#include "files.hpp"
#include "lang/compile.hpp"
#include "lang/diagnostic_printer.hpp"
#include "lang/format.hpp"

namespace {

struct fmt_args {
  std::vector<std::string> files;
  bool check = false;
};

int run_fmt(const fmt_args& a) {
  int result = sbs::cli::exit_ok;
  for (auto& file : a.files) {
    if (!sbs::cli::check_input_file(file)) return sbs::cli::exit_usage;  // the [file] diagnostic
    std::string why;
    auto read = sbs::read_source_file(file, why);
    if (!read) {
      fmt::print(stderr, "sbs fmt: error: cannot read '{}': {}\n", file, why);
      return sbs::cli::exit_usage;
    }
    std::string text = std::move(*read);
    sbs::diagnostics errors;
    auto formatted = sbs::format_source(text, file, &errors);
    if (!formatted) {
      fmt::print(stderr, "{}", sbs::format_diagnostics(errors, text));
      fmt::print(stderr, "sbs fmt: '{}' left as it is: it does not parse\n", file);
      result = sbs::cli::exit_failure;
      continue;
    }
    if (*formatted == text) continue;
    if (a.check) {
      fmt::print("{}\n", file);
      result = sbs::cli::exit_failure;
      continue;
    }
    // The shared writer (lang/output_file.hpp): a temporary beside the file, every write and
    // the close checked, then renamed: a crash or a full disk never leaves half a rule file.
    auto out = sbs::cli::open_output("fmt", file);
    if (!out) return sbs::cli::exit_failure;
    out->stream() << *formatted;
    if (!sbs::cli::commit_output("fmt", *out)) return sbs::cli::exit_failure;
  }
  return result;
}

const sbs::cli::command_registration fmt_command{"fmt", [](CLI::App& app, int& result) {
  auto args = std::make_shared<fmt_args>();
  auto* cmd = app.add_subcommand("fmt", "rewrite .sbs files in the canonical layout, keeping comments");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "Rewrites each FILE in place in the one canonical layout (indentation, spacing, one declaration or behavior a line, aligned groups), keeping every comment where it was. Formatting a formatted file changes nothing. A file that does not parse is left as it is, with its diagnostics. The file is replaced whole (a temporary renamed over it), never left half written.\n"
      "Examples:\n"
      "Format a copy of the paper's rules, then check that nothing is left to do:\n"
      "  cp rules/yamada-saito.sbs my.sbs\n"
      "  sbs fmt my.sbs\n"
      "  sbs fmt --check my.sbs\n"
      "Output:\n"
      "Nothing on standard output, except with --check: the name of each file that would change, one a line, and exit 1 if there is one. Each FILE is rewritten in place (without --check).");
  cmd->add_option("files", args->files, ".sbs files")->required();
  cmd->add_flag("--check", args->check, "write nothing; list the files that would change, exit 1 if any");
  cmd->callback([args, &result] { result = run_fmt(*args); });
}};

}  // namespace
