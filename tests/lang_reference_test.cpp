// The reference evaluator and the compiled table on a model built by hand.
#include <doctest/doctest.h>

#include "lang/reference.hpp"
#include "lang/table.hpp"

using namespace sbs;

namespace {
// Two states (a = 0, b = 1); B-1: if a -> act 0; B-2: if a and b -> act 0; B-3: if b -> act 0.
model tiny() {
  model m;
  m.states = {{"a", percept_kind::object, -1, {}}, {"b", percept_kind::object, -1, {}}};
  m.actions = {{"go", {}, {}}};
  auto add = [&](std::string id, int number, expr e) {
    behavior_def b;
    b.id = id;
    b.number = number;
    b.condition = e;
    b.action = 0;
    b.declared_in = 0;
    b.propositions = e.variables();
    m.behaviors.push_back(b);
  };
  expr a; a.add_var(0); add("B-1", 1, a);
  expr ab; ab.add_and(ab.add_var(0), ab.add_var(1)); add("B-2", 2, ab);
  expr b; b.add_var(1); add("B-3", 3, b);
  behavior_set s;
  s.name = "SBS-1";
  s.own = s.members = {1, 0, 2};
  m.sets.push_back(s);
  return m;
}
}  // namespace

TEST_CASE("more propositions win, then the smaller number, else the default") {
  auto m = tiny();
  CHECK(reference_decide(m, 0, 0b00) == -1);
  CHECK(reference_decide(m, 0, 0b01) == 0);
  CHECK(reference_decide(m, 0, 0b10) == 2);
  CHECK(reference_decide(m, 0, 0b11) == 1);
  auto t = decision_table::compile(m, 0);
  for (state_vector s = 0; s < 4; ++s) CHECK(t.decide(s) == reference_decide(m, 0, s));
}
