// `sbs lsp`: the language server on standard input and output (docs/lsp.md). Wiring only.
#include <unistd.h>

#include "command.hpp"
#include "lsp/server.hpp"

namespace {
const sbs::cli::command_registration lsp_command{"lsp", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("lsp", "the language server on stdio (LSP 3.17)");
  cmd->callback([&result] { result = sbs::lsp::serve(STDIN_FILENO, STDOUT_FILENO); });
}};
}  // namespace
