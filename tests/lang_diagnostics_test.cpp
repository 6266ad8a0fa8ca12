// Diagnostics as cli.md says: FILE:LINE:COL: error: MESSAGE [code], the line, a caret; notes.
#include <doctest/doctest.h>

#include "lang/compile.hpp"
#include "lang/diagnostic_printer.hpp"

using namespace sbs;

TEST_CASE("an error with its source line and a caret under the column") {
  std::string text = "states {\n  a = object(forwrd)\n}\n";
  auto out = compile_source(text, "rules.sbs");
  REQUIRE(out.diagnostics.size() >= 2);  // [situation-gap] at 1:1 comes first
  CHECK(format_diagnostic(out.diagnostics[1], text) ==
        "rules.sbs:2:14: error: unknown sensor group `forwrd` [unknown-name]\n"
        "  a = object(forwrd)\n"
        "             ^\n");
}

TEST_CASE("a duplicate with its note, each with line and caret") {
  diagnostic d{"f.sbs", {3, 5}, severity::error, "duplicate", "state `a` is defined twice", "a",
               {{{1, 2}, "first defined here"}}};
  std::string text = " a = x\n\n  b a = y\n";
  CHECK(format_diagnostic(d, text) ==
        "f.sbs:3:5: error: state `a` is defined twice [duplicate]\n"
        "  b a = y\n"
        "    ^\n"
        "f.sbs:1:2: note: first defined here\n"
        " a = x\n"
        " ^\n");
}

TEST_CASE("tabs are kept under the caret; control bytes are shown as '?'; no position = no quote") {
  diagnostic d{"f.sbs", {1, 3}, severity::warning, "tie", "m", "", {}};
  CHECK(format_diagnostic(d, "\t\x01x\n") == "f.sbs:1:3: warning: m [tie]\n\t?x\n\t ^\n");
  diagnostic e{"f.sbs", {}, severity::error, "file", "cannot read", "", {}};
  CHECK(format_diagnostic(e, "") == "f.sbs: error: cannot read [file]\n");
}

TEST_CASE("a syntax error says what was expected and what was found") {
  std::string text = "sbs A { B-1: if a b then go }\n";
  auto out = compile_source(text, "x.sbs");
  REQUIRE(out.diagnostics.size() >= 2);
  CHECK(format_diagnostic(out.diagnostics[1], text) ==
        "x.sbs:1:19: error: expected `then` (or `and`, `or`) after the condition, found `b` [syntax]\n"
        "sbs A { B-1: if a b then go }\n"
        "                  ^\n");
}
