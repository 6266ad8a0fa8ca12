#pragma once
// Diagnostics as GCC and Clang print them (docs/commands.md):
//   rules.sbs:12:5: error: unknown state `forwrd-object`; did you mean `forward-object`? [unknown-name]
//   B-1: if forwrd-object then stop
//           ^
// then each note the same way ("rules.sbs:3:3: note: first defined here").
#include <string>
#include <string_view>

#include "diagnostic.hpp"

namespace sbs {

/// One diagnostic with its source line and caret, and its notes; `text` is the file's text
/// (may be empty: then no source lines are printed). Ends with a newline.
std::string format_diagnostic(const diagnostic& d, std::string_view text);

/// All of them, in order.
std::string format_diagnostics(const diagnostics& ds, std::string_view text);

/// "error", "warning" or "note".
const char* severity_name(severity s);

}  // namespace sbs
