// The parser: the syntax tree, its positions and its comments.
#include <doctest/doctest.h>

#include "lang/parser.hpp"
#include "lang_test_util.hpp"

using namespace sbs;

TEST_CASE("positions of names, quantities, expressions") {
  std::string text =
      "sensors {\n"
      "  forward = 1 2 3 4\n"
      "}\n"
      "actions { go = drive(60 mm/s, -20mm/s) for 300 ms then turn-toward(robot) }\n"
      "sbs SBS-1 \"one \\\"robot\\\"\" extends SBS-0 {\n"
      "  B-3: if forward-object and (left-light or not x) then go \"why\"\n"
      "}\n";
  auto r = parse(text, "t.sbs");
  REQUIRE(r.diagnostics.empty());
  REQUIRE(r.file.sections.size() == 3);
  auto& sensors = std::get<ast::sensors_section>(r.file.sections[0]);
  CHECK(sensors.pos.line == 1);
  CHECK(sensors.end.line == 3);
  REQUIRE(sensors.groups.size() == 1);
  CHECK(sensors.groups[0].name.text == "forward");
  CHECK(sensors.groups[0].name.pos.line == 2);
  CHECK(sensors.groups[0].name.pos.column == 3);
  CHECK(sensors.groups[0].sensors == std::vector<long long>{1, 2, 3, 4});
  CHECK(sensors.groups[0].sensor_pos[3].column == 19);

  auto& actions = std::get<ast::actions_section>(r.file.sections[1]);
  REQUIRE(actions.actions.size() == 1);
  auto& steps = actions.actions[0].steps;
  REQUIRE(steps.size() == 2);
  CHECK(steps[0].primitive.text == "drive");
  REQUIRE(steps[0].args.size() == 2);
  CHECK(steps[0].args[0].value->value == 60);
  CHECK(steps[0].args[0].value->unit == "mm/s");
  CHECK(steps[0].args[1].value->value == -20);
  CHECK(steps[0].args[1].value->unit == "mm/s");
  CHECK(steps[0].args[1].pos.column == 31);
  REQUIRE(steps[0].duration);
  CHECK(steps[0].duration->value == 300);
  CHECK(steps[0].duration->unit == "ms");
  CHECK(steps[1].primitive.text == "turn-toward");
  CHECK(steps[1].args[0].word->text == "robot");

  auto& set = std::get<ast::sbs_section>(r.file.sections[2]);
  CHECK(set.name.text == "SBS-1");
  CHECK(set.description == "one \"robot\"");
  CHECK(set.extends->text == "SBS-0");
  REQUIRE(set.behaviors.size() == 1);
  auto& b = set.behaviors[0];
  CHECK(b.id.text == "B-3");
  CHECK(b.id.pos.line == 6);
  CHECK(b.id.pos.column == 3);
  CHECK(b.action.text == "go");
  CHECK(b.description == "why");
  auto& e = b.condition;
  auto& root = e.nodes.at(static_cast<size_t>(e.root));
  CHECK(root.kind == ast::expression::op::and_);
  CHECK(root.pos.column == 26);  // the `and`
  CHECK(e.pos().column == 11);   // the expression starts at forward-object
  auto& rhs = e.nodes.at(static_cast<size_t>(root.rhs));
  CHECK(rhs.kind == ast::expression::op::paren);
  auto& orr = e.nodes.at(static_cast<size_t>(rhs.lhs));
  CHECK(orr.kind == ast::expression::op::or_);
  auto& n = e.nodes.at(static_cast<size_t>(orr.rhs));
  CHECK(n.kind == ast::expression::op::not_);
  CHECK(e.nodes.at(static_cast<size_t>(n.lhs)).name == "x");
  CHECK(e.nodes.at(static_cast<size_t>(n.lhs)).pos.column == 49);
}

TEST_CASE("comments are kept with their places, once each, even across error recovery") {
  std::string text =
      "# head\n"
      "states {  # after brace\n"
      "  a = object(f)   # trailing\n"
      "  b = = # in a broken line\n"
      "  # own line\n"
      "}\n";
  auto r = parse(text, "t.sbs");
  CHECK(r.diagnostics.size() == 1);
  REQUIRE(r.file.comments.size() == 5);
  CHECK(r.file.comments[0].text == "# head");
  CHECK(r.file.comments[0].own_line);
  CHECK(r.file.comments[1].text == "# after brace");
  CHECK_FALSE(r.file.comments[1].own_line);
  CHECK(r.file.comments[2].pos.line == 3);
  CHECK(r.file.comments[2].pos.column == 19);
  CHECK(r.file.comments[3].text == "# in a broken line");
  CHECK(r.file.comments[4].own_line);
  CHECK(r.file.comments[4].pos.line == 5);
}

TEST_CASE("states section keeps items in order, nevers included") {
  auto r = parse("states { a = object(f)  never a and not b  b = no-light }", "t.sbs");
  REQUIRE(r.diagnostics.empty());
  auto& s = std::get<ast::states_section>(r.file.sections.at(0));
  REQUIRE(s.items.size() == 3);
  CHECK(std::holds_alternative<ast::state_decl>(s.items[0]));
  CHECK(std::holds_alternative<ast::never_decl>(s.items[1]));
  CHECK(std::get<ast::state_decl>(s.items[2]).kind.text == "no-light");
  CHECK_FALSE(std::get<ast::state_decl>(s.items[2]).group);
}

TEST_CASE("every syntax error of a file in one run, each where it is") {
  std::string text =
      "sensors { forward = }\n"        // 1:21 expected indices
      "states {\n"
      "  a = object(forward\n"          // 3:21... expected ')'
      "  b = light(back)\n"
      "}\n"
      "actions { go = drive(1 mm/s 2 mm/s) }\n"  // expected ')' or ','
      "sbs X { B-1 if a then go\n"      // expected ':'
      "  B-2: if a and then go\n"       // expected a state name after and
      "  B-3: if b then go }\n"
      "nonsense here\n"                  // expected a section
      "default go\n";
  auto r = parse(text, "t.sbs");
  CHECK(test::summary(r.diagnostics) ==
        "1:21 syntax\n4:3 syntax\n6:29 syntax\n7:13 syntax\n8:17 syntax\n10:1 syntax\n");
  // What parsed around the errors is kept.
  auto& set = std::get<ast::sbs_section>(r.file.sections.at(3));
  REQUIRE(set.behaviors.size() == 1);
  CHECK(set.behaviors[0].id.text == "B-3");
  CHECK(std::holds_alternative<ast::default_section>(r.file.sections.back()));
}

TEST_CASE("a missing '}' is reported and the next section still parses") {
  auto r = parse("sensors { forward = 1 2\nstates { a = object(forward) }\ndefault go\n", "t.sbs");
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(r.diagnostics[0].pos.line == 2);
  CHECK(r.diagnostics[0].message.find("expected '}'") == 0);
  CHECK(r.file.sections.size() == 3);
}
