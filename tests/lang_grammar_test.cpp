// The grammar: PEGTL's analysis finds no problem; lexical rules of docs/language.md.
#include <doctest/doctest.h>

#include <tao/pegtl/contrib/analyze.hpp>

#include "lang/grammar.hpp"
#include "lang/parser.hpp"
#include "lang_test_util.hpp"

namespace pegtl = tao::pegtl;
namespace g = sbs::grammar;

namespace {
template <class Rule>
bool matches_all(const std::string& s) {
  pegtl::memory_input in(s, "t");
  try {
    return pegtl::parse<pegtl::seq<Rule, pegtl::eof>>(in);
  } catch (const pegtl::parse_error&) {
    return false;
  }
}
}  // namespace

TEST_CASE("the grammar has no infinite loops or left recursion (pegtl::analyze)") {
  CHECK(pegtl::analyze<g::file>(-1) == 0);
}

TEST_CASE("identifiers") {
  CHECK(matches_all<g::identifier>("forward-object"));
  CHECK(matches_all<g::identifier>("B-12"));
  CHECK(matches_all<g::identifier>("t_M"));
  CHECK(matches_all<g::identifier>("S1"));
  CHECK(matches_all<g::identifier>("a-b-c_1"));
  CHECK_FALSE(matches_all<g::identifier>("a--b"));
  CHECK_FALSE(matches_all<g::identifier>("a-"));
  CHECK_FALSE(matches_all<g::identifier>("1a"));
  CHECK_FALSE(matches_all<g::identifier>("-a"));
  CHECK_FALSE(matches_all<g::identifier>("T->X"));
}

TEST_CASE("keywords are not names, but names may start with one") {
  for (auto kw : {"sensors", "states", "actions", "recognizer", "situations", "sbs", "extends",
                  "if", "then", "and", "or", "not", "default", "initial", "never", "for"})
    CHECK_FALSE(matches_all<g::name>(kw));
  CHECK(matches_all<g::name>("not-x"));
  CHECK(matches_all<g::name>("android"));
  CHECK(matches_all<g::name>("iffy"));
  CHECK(matches_all<g::name>("for_ever"));
}

TEST_CASE("numbers and quantities") {
  for (auto q : {"300", "-20", "0.5", "+3", "100 ms", "100ms", "60 mm/s", "-90 deg", "50%", "5 s", "3 mm"})
    CHECK_MESSAGE(matches_all<g::quantity>(q), q);
  for (auto q : {"1.", ".5", "1e5", "100 msx", "3 sec"}) CHECK_MESSAGE(!matches_all<g::quantity>(q), q);
}

TEST_CASE("strings: one line, \\\" and \\\\ escapes") {
  CHECK(matches_all<g::string_lit>(R"("a \"b\" \\ c")"));
  CHECK_FALSE(matches_all<g::string_lit>("\"abc"));
  CHECK_FALSE(matches_all<g::string_lit>("\"a\nb\""));
  CHECK_FALSE(matches_all<g::string_lit>(R"("a \n")"));
}

TEST_CASE("T->X reads as T, ->, X in a situation") {
  auto r = sbs::parse("situations { S = T->X }", "t.sbs");
  REQUIRE(r.diagnostics.empty());
  auto& sec = std::get<sbs::ast::situations_section>(r.file.sections.at(0));
  auto& s = std::get<sbs::ast::situation_decl>(sec.items.at(0));
  CHECK(s.set.text == "X");
  CHECK(s.condition.nodes.at(static_cast<size_t>(s.condition.root)).name == "T");
}

TEST_CASE("the paper's file parses without a diagnostic") {
  auto r = sbs::parse(sbs::test::read_text(sbs::test::paper_path()), "yamada-saito.sbs");
  CHECK(r.diagnostics.empty());
  CHECK(r.file.sections.size() == 10);  // sensors states actions recognizer situations 4*sbs default
}
