#pragma once
// Parsing: .sbs text -> syntax tree + syntax diagnostics. No names are resolved here (that is
// the checker's job), so `sbs fmt` and `sbs lint` can work on any file that parses, even
// partly: after a syntax error the parser skips the broken line and goes on.
#include <cstddef>
#include <string>
#include <string_view>

#include "ast.hpp"
#include "diagnostic.hpp"

namespace sbs {

/// Limits that keep bad input from crashing or hanging the parser (each one is a diagnostic).
struct parse_limits {
  std::size_t max_bytes = 8u << 20;        ///< a rule file is a few KB; 8 MiB is far beyond
  int max_nesting = 200;                   ///< nested `not` / parentheses in one expression
  std::size_t max_expression_nodes = 4000; ///< names and operators in one expression
  std::size_t max_errors = 50;             ///< syntax errors reported before giving up
};

/// A syntax tree and the syntax errors met while building it.
struct parse_result {
  ast::file file;
  sbs::diagnostics diagnostics;  ///< all [syntax] errors, in file order
};

/// Parses `text`; `file_name` goes into the diagnostics. Never throws on bad input.
parse_result parse(std::string_view text, const std::string& file_name,
                   const parse_limits& limits = {});

}  // namespace sbs
