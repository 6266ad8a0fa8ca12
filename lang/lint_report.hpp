#pragma once
// The JSON report of lint (docs/lint.md). Text is diagnostic_printer.hpp's, SARIF is sarif.hpp's.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lint.hpp"

namespace sbs {

/// One lint result (one file) as docs/lint.md's JSON entries: appends to `diagnostics` and
/// `coverage` arrays. Counts are JSON integers, except 2^64, which is written as a double
/// (exact: a power of two).
void append_lint_json(const lint_result& r, const std::string& file, nlohmann::json& diagnostics,
                      nlohmann::json& coverage);

/// A count as a JSON number (see append_lint_json).
nlohmann::json count_json(lint_bdd::count_t n);

}  // namespace sbs
