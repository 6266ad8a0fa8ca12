// `sbs lsp`: the language server on standard input and output (docs/lsp.md). Wiring only.
#include <unistd.h>

#include "command.hpp"
#include "lsp/server.hpp"

namespace {
const sbs::cli::command_registration lsp_command{"lsp", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("lsp", "the language server on stdio (LSP 3.17)");
  cmd->footer(  // the page's DESCRIPTION, EXAMPLES, OUTPUT and FILES (cli/docgen.cpp)
      "The language server editors start to work on .sbs files: diagnostics as you type (sbs lint's, with their codes), hover (what a name is; a behavior's rank and wins per set), go to definition, references, rename, completion of names and keywords, code actions for the fixes lint suggests, formatting (sbs fmt's), document symbols. It speaks JSON-RPC with Content-Length frames on standard input and output (LSP 3.17) and logs nothing to standard output. Setting it up in Neovim and VS Code: docs/lsp.md.\n"
      "Examples:\n"
      "An editor's session by hand: initialize, shutdown, exit (the reply to each request is printed):\n"
      "  lsp_msg() { printf 'Content-Length: %d\\r\\n\\r\\n%s' \"${#1}\" \"$1\"; }\n"
      "  { lsp_msg '{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"initialize\",\"params\":{}}'\n"
      "    lsp_msg '{\"jsonrpc\":\"2.0\",\"id\":2,\"method\":\"shutdown\"}'\n"
      "    lsp_msg '{\"jsonrpc\":\"2.0\",\"method\":\"exit\"}'; } | sbs lsp\n"
      "Output:\n"
      "LSP messages on standard output, each a Content-Length header and a JSON body: the initialize result with the server's capabilities, replies to requests, and diagnostics notifications. Exit 0 after shutdown and exit, 1 when the input ends without them (as the protocol says).");
  cmd->callback([&result] { result = sbs::lsp::serve(STDIN_FILENO, STDOUT_FILENO); });
}};
}  // namespace
