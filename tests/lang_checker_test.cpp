// The checker: each error code, at its place; the model built from the paper's file.
#include <doctest/doctest.h>

#include "lang/compile.hpp"
#include "lang_test_util.hpp"

using namespace sbs;
using test::frame;

namespace {
diagnostics errors_of(const std::string& text) { return compile_source(text, "t.sbs").diagnostics; }
diagnostic only(const diagnostics& ds) {
  REQUIRE(ds.size() == 1);
  return ds[0];
}
}  // namespace

TEST_CASE("the paper's file: the model") {
  auto out = compile_file(test::paper_path());
  REQUIRE(out.diagnostics.empty());
  REQUIRE(out.rules);
  auto& m = out.rules->model;
  CHECK(m.groups.size() == 4);
  CHECK(m.groups[m.find_group("forward")].sensors == std::vector<int>{1, 2, 3, 4});
  CHECK(m.states.size() == 16);
  CHECK(m.states[m.find_state("back-robot-leaving")].kind == percept_kind::robot_leaving);
  CHECK(m.actions.size() == 10);
  CHECK(m.behaviors.size() == 19);
  CHECK(m.sets.size() == 4);
  CHECK(m.sets[m.find_set("SBS-1")].members.size() == 5);
  CHECK(m.sets[m.find_set("SBS-2")].members.size() == 9);
  CHECK(m.sets[m.find_set("SBS-3")].members.size() == 15);
  CHECK(m.sets[m.find_set("SBS-4")].members == m.sets[m.find_set("SBS-1")].members);
  CHECK(m.params.cycle_s == doctest::Approx(0.1));
  CHECK(m.params.t_M_s == 300);
  CHECK(m.params.t_T == 10);
  CHECK(m.situations[m.situation_of(true, false)].name == "S3");
  CHECK(m.sets[m.situations[m.situation_of(true, false)].set].name == "SBS-3");
  CHECK(m.situations[m.initial_situation].name == "S4");
  CHECK(m.actions[m.default_action].name == "go-ahead");
  auto& b10 = m.behaviors[m.find_behavior("B-10")];
  CHECK(b10.number == 10);
  CHECK(b10.propositions.size() == 2);
  auto& pc = m.actions[m.find_action("push-clockwise")].steps.at(0);
  CHECK(pc.kind == primitive::drive);
  CHECK(pc.left_mm_s < pc.right_mm_s);  // veers left, toward the light: the box turns clockwise
  CHECK(pc.duration_s == doctest::Approx(0.3));
  auto& sp = m.actions[m.find_action("side-push")].steps;
  REQUIRE(sp.size() == 4);
  CHECK(sp[0].angle_deg == 90);
  CHECK(sp[2].angle_deg == -90);
  // SBS-2's precedence: B-1, B-8, B-9 (3 propositions), then B-2..B-7.
  std::vector<std::string> ids;
  for (int b : m.sets[m.find_set("SBS-2")].members) ids.push_back(m.behaviors[b].id);
  CHECK(ids == std::vector<std::string>{"B-1", "B-8", "B-9", "B-2", "B-3", "B-4", "B-5", "B-6", "B-7"});
}

TEST_CASE("[unknown-name] for a state, action, set, group, situation, primitive, with did-you-mean") {
  auto d = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if forwrd then go }")));
  CHECK(d.code == "unknown-name");
  CHECK(d.pos.line == 7);
  CHECK(d.pos.column == 19);

  auto d2 = only(errors_of(frame("  forward-object = object(forward)",
                                  "sbs A-1 { B-1: if forwrd-object then go }")));
  CHECK(d2.message == "unknown state `forwrd-object`; did you mean `forward-object`?");

  auto d3 = only(errors_of(frame("  a = object(forwrd)", "sbs A-1 { B-1: if a then go }")));
  CHECK(d3.message == "unknown sensor group `forwrd`; did you mean `forward`?");
  CHECK(d3.pos.line == 3);
  CHECK(d3.pos.column == 14);

  auto d4 = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then haltt }")));
  CHECK(d4.message == "unknown action `haltt`; did you mean `halt`?");

  auto d5 = only(errors_of(frame("  a = object(forward)", "sbs A-1 extends A-2 { B-1: if a then go }")));
  CHECK(d5.message == "unknown behavior set `A-2`; did you mean `A-1`?");
  CHECK(d5.pos.column == 17);

  auto d6 = errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }",
                            "situations { S1 = M -> A-1  S2 = not M -> A-1  initial S3 }"));
  CHECK(only(d6).message == "unknown situation `S3`; did you mean `S1`?");

  auto t = frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }");
  t.replace(t.find("stop()"), 6, "stopp()");
  CHECK(only(errors_of(t)).message == "unknown motor primitive `stopp`; did you mean `stop`?");

  auto d8 = only(errors_of(frame("  a = objct(forward)", "sbs A-1 { B-1: if a then go }")));
  CHECK(d8.message == "unknown percept `objct`; did you mean `object`?");
}

TEST_CASE("[duplicate] with a note at the first definition") {
  auto d = only(errors_of(frame("  a = object(forward)\n  a = object(back)", "sbs A-1 { B-1: if a then go }")));
  CHECK(d.code == "duplicate");
  CHECK(d.pos.line == 4);
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].message == "first defined here");
  CHECK(d.notes[0].pos.line == 3);
  CHECK(d.notes[0].pos.column == 3);

  auto d2 = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }\nsbs A-2 { B-1: if a then halt }")));
  CHECK(d2.code == "duplicate");
  CHECK(d2.message == "behavior `B-1` is defined twice");
  CHECK(d2.pos.line == 8);

  auto d3 = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go  C-1: if not a then go }")));
  CHECK(d3.code == "duplicate");
  CHECK(d3.message.find("both have number 1") != std::string::npos);

  auto d4 = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }\ndefault halt")));
  CHECK(d4.code == "duplicate");
  CHECK(d4.message.find("a second `default` section") == 0);
}

TEST_CASE("[unit]: wrong units, unknown parameters, primitives' arguments") {
  auto with = [](const std::string& extra) {
    return frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }\n" + extra);
  };
  auto d = only(errors_of(with("recognizer { t_M = 300 ms }")));
  CHECK(d.code == "unit");
  CHECK(d.message == "`t_M` takes a time in s, not `ms`");
  CHECK(d.pos.column == 20);
  auto d2 = only(errors_of(with("recognizer { cycles = 100 ms }")));
  CHECK(d2.code == "unit");
  CHECK(d2.message == "unknown recognizer parameter `cycles`; did you mean `cycle`?");
  CHECK(only(errors_of(with("recognizer { t_T = 2.5 }"))).code == "unit");
  CHECK(only(errors_of(with("recognizer { object-threshold = 450 mm/s }"))).code == "unit");
  CHECK(errors_of(with("recognizer { light-tolerance = 10 % cycle = 0.5 s t_T = 3 }")).empty());
  // push-group takes a group's name; a parameter that takes a number refuses a name.
  CHECK(errors_of(with("recognizer { push-group = back }")).empty());
  auto pg = only(errors_of(with("recognizer { push-group = bakc }")));
  CHECK(pg.code == "unknown-name");
  CHECK(pg.message == "unknown sensor group `bakc`; did you mean `back`?");
  CHECK(pg.pos.line == 8);
  CHECK(pg.pos.column == 27);
  auto pg2 = only(errors_of(with("recognizer { push-group = 3 }")));
  CHECK(pg2.code == "unit");
  CHECK(pg2.message == "`push-group` takes the name of a sensor group, not a bare number");
  auto pg3 = only(errors_of(with("recognizer { t_T = forward }")));
  CHECK(pg3.code == "unit");
  CHECK(pg3.message == "`t_T` takes a bare whole number (a count), not the name `forward`");
  CHECK(pg3.pos.column == 20);

  auto act = [](const std::string& a) {
    return frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }\nactions { x = " + a + " }");
  };
  // A second actions section is a duplicate; keep the checks on the action itself.
  auto codes = [&](const std::string& a) {
    std::string s;
    for (auto d : errors_of(act(a)))
      if (d.code != "duplicate") s += d.code + " ";
    return s;
  };
  CHECK(codes("drive(60, 60 mm/s)") == "unit ");
  CHECK(codes("drive(60 mm/s)") == "syntax ");
  CHECK(codes("turn(90)") == "unit ");
  CHECK(codes("turn(90 deg, 40 mm/s)") == "");
  CHECK(codes("turn(90 deg) for 1 s") == "syntax ");
  CHECK(codes("turn-toward(box)") == "syntax ");
  CHECK(codes("turn-toward(robot, 40 mm/s)") == "");
  CHECK(codes("stop(1 s)") == "syntax ");
  CHECK(codes("stop() for 5 deg") == "unit ");
}

TEST_CASE("proximity thresholds in mm: kept as mm with their place; other units refused") {
  auto with = [](const std::string& extra) {
    return frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }\nrecognizer {\n" + extra + "\n}");
  };
  auto ok = compile_source(with("  object-threshold = 20 mm\n  presence-threshold = 45.5 mm"), "t.sbs");
  REQUIRE(ok.diagnostics.empty());
  REQUIRE(ok.rules);
  auto& p = ok.rules->model.params;
  REQUIRE(p.object_threshold_mm);
  CHECK(p.object_threshold_mm->mm == 20);
  CHECK(p.object_threshold_mm->pos.line == 9);
  CHECK(p.object_threshold_mm->pos.column == 22);
  REQUIRE(p.presence_threshold_mm);
  CHECK(p.presence_threshold_mm->mm == 45.5);
  CHECK(p.object_threshold == recognizer_params{}.object_threshold);  // the raw field unused
  // A raw number stays raw, exactly as before.
  auto raw = compile_source(with("  object-threshold = 300"), "t.sbs");
  REQUIRE(raw.rules);
  CHECK_FALSE(raw.rules->model.params.object_threshold_mm);
  CHECK(raw.rules->model.params.object_threshold == 300);
  // Wrong units, at the quantity, in docs/language.md's words.
  auto d = only(errors_of(with("  presence-threshold = 30 mm/s")));
  CHECK(d.code == "unit");
  CHECK(d.message == "`presence-threshold` takes a bare raw proximity reading or a distance in mm, not `mm/s`");
  CHECK(d.pos.line == 9);
  CHECK(d.pos.column == 24);
  CHECK(only(errors_of(with("  object-threshold = 2 s"))).code == "unit");
  CHECK(only(errors_of(with("  object-threshold = -5 mm"))).message == "`object-threshold` must not be negative");
  // A change of reading and the light keys are no proximity level: no mm.
  auto c = only(errors_of(with("  change-threshold = 20 mm")));
  CHECK(c.message == "`change-threshold` takes a bare raw sensor reading, not `mm`");
  CHECK(only(errors_of(with("  light-change-threshold = 20 mm"))).code == "unit");
  CHECK(only(errors_of(with("  light-tolerance = 20 mm"))).code == "unit");
}

TEST_CASE("[cycle]: extends loops") {
  auto ds = errors_of(frame("  a = object(forward)",
                            "sbs A-1 extends A-3 { B-1: if a then go }\nsbs A-2 extends A-1 {}\n"
                            "sbs A-3 extends A-2 {}"));
  auto d = only(ds);
  CHECK(d.code == "cycle");
  CHECK(d.message == "`extends` loops: A-1 -> A-3 -> A-2 -> A-1");
  CHECK(d.pos.line == 7);
  CHECK(d.pos.column == 17);
  CHECK(only(errors_of(frame("  a = object(forward)", "sbs A-1 extends A-1 { B-1: if a then go }"))).code == "cycle");
}

TEST_CASE("[situation-gap] and [situation-overlap]") {
  auto gap = errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }",
                             "situations { S1 = M and T -> A-1  S2 = not M -> A-1 }"));
  auto d = only(gap);
  CHECK(d.code == "situation-gap");
  CHECK(d.message == "no situation covers `M and not T`");
  CHECK(d.pos.line == 6);

  auto over = errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }",
                              "situations { S1 = M -> A-1  S2 = T -> A-1  S3 = not M and not T -> A-1 }"));
  auto o = only(over);
  CHECK(o.code == "situation-overlap");
  CHECK(o.message == "situations `S1` and `S2` both cover `M and T`");
  CHECK(o.pos.column == 29);
  REQUIRE(o.notes.size() == 1);
  CHECK(o.notes[0].pos.column == 14);

  auto u = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }",
                                 "situations { S1 = M or X -> A-1  S2 = not M -> A-1 }")));
  CHECK(u.code == "unknown-name");
}

TEST_CASE("behavior numbers, keywords, and other [syntax] checks of the checker") {
  auto d = only(errors_of(frame("  a = object(forward)", "sbs A-1 { B-x: if a then go }")));
  CHECK(d.code == "syntax");
  CHECK(d.message.find("has no number") != std::string::npos);
  CHECK(only(errors_of(frame("  a = object(forward)", "sbs A-1 { B1: if a then go }"))).code == "syntax");
  CHECK(only(errors_of(frame("  a = object(forward)\n  b = no-light(back)", "sbs A-1 { B-1: if a then go }"))).code == "syntax");
  CHECK(only(errors_of(frame("  a = object", "sbs A-1 { B-1: if a then go }"))).code == "syntax");
  auto big = frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }");
  big.replace(big.find("6 7"), 3, "6 9");
  CHECK(only(errors_of(big)).message.find("sensor index 9 is out of range") == 0);
  auto nodefault = frame("  a = object(forward)", "sbs A-1 { B-1: if a then go }");
  nodefault.erase(nodefault.find("default go"));
  CHECK(only(errors_of(nodefault)).message.find("missing `default ACTION`") == 0);
}

TEST_CASE("names may be used before their definition; `extends` of an empty set equals it") {
  std::string text =
      "default go\n"
      "sbs A-2 extends A-1 {}\n"
      "situations { S1 = M -> A-1  S2 = not M -> A-2 }\n"
      "sbs A-1 { B-1: if a then go  B-2: if not a then halt }\n"
      "states { a = object(forward) }\n"
      "actions { go = drive(60 mm/s, 60 mm/s)  halt = stop() }\n"
      "sensors { forward = 1 2 3 4 }\n";
  auto out = compile_source(text, "t.sbs");
  REQUIRE(out.diagnostics.empty());
  auto& m = out.rules->model;
  CHECK(m.sets[0].name == "A-2");
  CHECK(m.sets[0].members == m.sets[1].members);
  CHECK(m.situations[m.initial_situation].name == "S2");  // no `initial`: the (not M, not T) one
}

TEST_CASE("at most 64 states") {
  std::string states;
  for (int i = 0; i < 65; ++i) states += "  s" + std::to_string(i) + " = object(forward)\n";
  auto ds = errors_of(frame(states, "sbs A-1 { B-1: if s0 then go }"));
  auto d = only(ds);
  CHECK(d.message.find("too many states") == 0);
  CHECK(d.pos.line == 3 + 64);
}
