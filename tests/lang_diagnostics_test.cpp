// Diagnostics as docs/commands.md says: FILE:LINE:COL: error: MESSAGE [code], the line, a caret; notes.
#include <doctest/doctest.h>
#include <unistd.h>  // getpid: scratch names of this process (two runs may share /tmp)

#include <filesystem>
#include <fstream>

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

namespace {
// The diagnostics of `text` with their lines and carets, as `sbs check` prints them.
std::string printed(const std::string& text) {
  return format_diagnostics(compile_source(text, "u.sbs").diagnostics, text);
}
// The paper's frame with one actions section.
std::string with_actions(const std::string& actions) {
  return "sensors { forward = 1 2 3 4 }\nstates { a = object(forward) }\nactions {\n" + actions +
         "}\nsituations { S1 = M or not M -> A-1 }\nsbs A-1 { B-1: if a then go }\ndefault go\n";
}
}  // namespace

TEST_CASE("a mistyped unit is named, with the units and the nearest one, at the unit") {
  // `msec`: the nearest duration unit is `ms`; the next, correct line gets no error.
  CHECK(printed(with_actions("  go = stop() for 300 msec\n  halt = stop()\n")) ==
        "u.sbs:4:23: error: unknown unit 'msec'; units are s, ms, mm, mm/s, deg, %; did you mean `ms`? [syntax]\n"
        "  go = stop() for 300 msec\n"
        "                      ^\n");
  // `ms/s` is read whole (not `ms` then a stray '/'); for a duration `ms` is nearest.
  CHECK(printed(with_actions("  go = stop() for 300 ms/s\n  halt = stop()\n")) ==
        "u.sbs:4:23: error: unknown unit 'ms/s'; units are s, ms, mm, mm/s, deg, %; did you mean `ms`? [syntax]\n"
        "  go = stop() for 300 ms/s\n"
        "                      ^\n");
  // A wheel speed: `mm/sec` -> `mm/s`.
  CHECK(printed(with_actions("  go = drive(60 mm/sec, 60 mm/s)\n  halt = stop()\n")) ==
        "u.sbs:4:17: error: unknown unit 'mm/sec'; units are s, ms, mm, mm/s, deg, %; did you mean `mm/s`? [syntax]\n"
        "  go = drive(60 mm/sec, 60 mm/s)\n"
        "                ^\n");
  // A bare number followed by the next item on the same line is not a unit.
  auto ok = compile_source("recognizer { t_T = 10  push-cycles = 5 }\n", "r.sbs");
  for (auto& d : ok.diagnostics) CHECK(d.message.find("unknown unit") == std::string::npos);
}

TEST_CASE("a duration or a count beyond its limit is refused at its place, not wrapped") {
  // 214748365 s is 2^31 cycles of 100 ms: it once wrapped to one cycle.
  CHECK(printed(with_actions("  go = stop() for 214748365 s\n")) ==
        "u.sbs:4:19: error: `for` takes at most 86400 s (a day), not 214748365 s [unit]\n"
        "  go = stop() for 214748365 s\n"
        "                  ^\n");
  CHECK(printed(with_actions("  go = stop() for 86400 s\n")).empty());
  auto t = compile_source("recognizer { t_M = 100000 s }\n", "r.sbs");
  bool said = false;
  for (auto& d : t.diagnostics) said |= d.message == "`t_M` takes at most 86400 s (a day), not 100000 s";
  CHECK(said);
  auto n = compile_source("recognizer { t_T = 99999999999999999999 }\n", "r.sbs");
  said = false;
  for (auto& d : n.diagnostics) said |= d.message == "`t_T` takes at most 1000000000, not 1e+20";
  CHECK(said);
}

TEST_CASE("a character beyond ASCII where it does not belong is named, with its code point") {
  // `gö-ahead`: the `g` is read as a name, then the 'ö' is found (line 9, byte column 10).
  const std::string text = with_actions("  go-ahead = stop()\n") + "default gö-ahead\n";
  const auto out = printed(text);
  CHECK(out.find("u.sbs:9:10: error: expected a section: sensors, states, actions, recognizer, situations, sbs or "
                 "default, found 'ö' (U+00F6) [syntax]\n"
                 "default gö-ahead\n"
                 "         ^\n") != std::string::npos);
  CHECK(out.find("byte 0x") == std::string::npos);
  // Four bytes, one character.
  CHECK(printed(with_actions("  go = \xF0\x9F\x98\x80stop()\n")).find("found '\xF0\x9F\x98\x80' (U+1F600) [syntax]") !=
        std::string::npos);
  // Bytes that are not UTF-8 stay bytes.
  CHECK(printed(with_actions("  go = \xFFstop()\n")).find("found byte 0xff [syntax]") != std::string::npos);
  CHECK(printed(with_actions("  go = \xC3(stop()\n")).find("found byte 0xc3 [syntax]") != std::string::npos);
}

TEST_CASE("a behavior number too large is said to be too large, at its digits") {
  const std::string text = with_actions("  go = stop()\n");
  const std::string big = std::string(text).replace(text.find("B-1:"), 4, "B-99999999999999999999999:");
  CHECK(printed(big).find("u.sbs:7:13: error: behavior ID `B-99999999999999999999999`: its number is too large "
                          "(at most 999999999) [syntax]\n"
                          "sbs A-1 { B-99999999999999999999999: if a then go }\n"
                          "            ^\n") != std::string::npos);
  CHECK(printed(big).find("has no number") == std::string::npos);
  // Nine digits are a number; leading zeros do not count.
  CHECK(printed(std::string(text).replace(text.find("B-1:"), 4, "B-999999999:")).empty());
  CHECK(printed(std::string(text).replace(text.find("B-1:"), 4, "B-0000000000007:")).empty());
  CHECK(printed(std::string(text).replace(text.find("B-1:"), 4, "B-x:")).find("has no number") != std::string::npos);
}

TEST_CASE("a UTF-8 byte order mark at the start is skipped, as merge skips it in JSON") {
  const std::string frame = with_actions("  go = stop()\n");
  CHECK(printed(frame).empty());
  CHECK(printed("\xEF\xBB\xBF" + frame).empty());  // was: found byte 0xef [syntax]
}

TEST_CASE("a file missing its `default`: the caret at the end of the last line, what to add") {
  std::string text = "sensors { forward = 1 2 3 4 }\nstates { a = object(forward) }\n"
                     "actions { go = stop() }\nsituations { S1 = M or not M -> A-1 }\n"
                     "sbs A-1 { B-1: if a then go }\n\n\n";
  auto out = compile_source(text, "d.sbs");
  REQUIRE(out.diagnostics.size() == 1);
  // Line 5 is the last with text; column 30 is just past its '}' (not line 8, col 1: empty).
  CHECK(format_diagnostic(out.diagnostics[0], text) ==
        "d.sbs:5:30: error: missing `default ACTION`: add a line `default go` at the end of the "
        "file, naming the action taken when no behavior applies (the paper's: go-ahead) [syntax]\n"
        "sbs A-1 { B-1: if a then go }\n"
        "                             ^\n");
}

TEST_CASE("a source line with bytes that are not UTF-8 is echoed escaped, as Clang does") {
  diagnostic d{"f.sbs", {1, 5}, severity::error, "syntax", "m", "", {}};
  // 0xFF is never UTF-8; the caret moves by the 4 columns of `<FF>`. Valid UTF-8 (é) stays
  // as it is and takes one column.
  CHECK(format_diagnostic(d, "a\xff" "b x\n") == "f.sbs:1:5: error: m [syntax]\na<FF>b x\n       ^\n");
  CHECK(format_diagnostic(d, "\xc3\xa9" "b x\n") == "f.sbs:1:5: error: m [syntax]\n\xc3\xa9" "b x\n   ^\n");
  // A truncated sequence and a stray continuation byte.
  diagnostic e{"f.sbs", {1, 1}, severity::error, "syntax", "m", "", {}};
  CHECK(format_diagnostic(e, "\xc3 \x80\n") == "f.sbs:1:1: error: m [syntax]\n<C3> <80>\n^\n");
}

TEST_CASE("compile_file hands back the very text it compiled, for printing its lines") {
  // `sbs run --watch` printed the lines of a second read, which could be a newer text.
  auto path = std::filesystem::temp_directory_path() / ("sbs_compiled_text_" + std::to_string(::getpid()) + ".sbs");
  std::string old_text = "states { a = object(forwrd) }\n";
  std::ofstream(path, std::ios::binary) << old_text;
  auto out = compile_file(path.string());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "# rewritten since\n";
  CHECK(out.source == old_text);
  CHECK(format_diagnostics(out.diagnostics, out.source).find("states { a = object(forwrd) }\n") != std::string::npos);
}
