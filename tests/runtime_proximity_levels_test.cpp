// Thresholds written in mm become each robot's raw readings (runtime/proximity_levels.hpp), in
// the controller too; what a file asks beyond a robot (runtime/robot_fit.hpp); the controller
// saturates wheel speeds at the body's top speed.
#include <doctest/doctest.h>

#include <cmath>

#include "lang/compile.hpp"
#include "runtime/controller.hpp"
#include "runtime/proximity_levels.hpp"
#include "runtime/robot_fit.hpp"
#include "runtime/robot_model_file.hpp"
#include "runtime_fixture.hpp"

using namespace sbs;

namespace {
robot_model shipped(const std::string& name) {
  return load_robot_model(std::string(SBS_SOURCE_DIR) + "/robots/" + name + ".toml");
}
// paper_like_model with thresholds in mm at made-up places.
model with_mm(double object_mm, double presence_mm) {
  auto m = test::paper_like_model();
  m.params.object_threshold_mm = proximity_distance{object_mm, {7, 22}};
  m.params.presence_threshold_mm = proximity_distance{presence_mm, {8, 24}};
  return m;
}
}  // namespace

TEST_CASE("curve_reading: piecewise linear through the model's points, 0 beyond the last") {
  const auto k = shipped("khepera"), e = shipped("e-puck");
  // On the points themselves: the file's readings.
  CHECK(curve_reading(k.proximity_curve, 20) == 450);
  CHECK(curve_reading(k.proximity_curve, 50) == 150);
  CHECK(curve_reading(e.proximity_curve, 20) == 613);
  CHECK(curve_reading(e.proximity_curve, 50) == 31);
  // Between points: linear (Khepera 20..30 mm: 450..275; e-puck 10..15 mm: 1666..1011).
  CHECK(curve_reading(k.proximity_curve, 25) == doctest::Approx(362.5));
  CHECK(curve_reading(e.proximity_curve, 12) == doctest::Approx(1666 - 2.0 / 5 * 655));
  CHECK(curve_reading(k.proximity_curve, 4) == 1023);  // the plateau near the body
  CHECK(curve_reading(k.proximity_curve, 130) == 0);
  CHECK(curve_zero_mm(k.proximity_curve) == 120);
  CHECK(curve_zero_mm(e.proximity_curve) == 70);
}

TEST_CASE("raw_params: the same file, each robot's own raw thresholds; raw files unchanged") {
  const auto k = shipped("khepera"), e = shipped("e-puck");
  const auto m = with_mm(20, 50);
  auto pk = raw_params(m, k), pe = raw_params(m, e);
  CHECK(pk.object_threshold == 450);
  CHECK(pk.presence_threshold == 150);
  CHECK(pe.object_threshold == 613);
  CHECK(pe.presence_threshold == 31);
  CHECK_FALSE(pk.object_threshold_mm);
  CHECK(pk.change_threshold == m.params.change_threshold);  // a change of reading: not touched
  // The model keeps the mm.
  CHECK(m.params.object_threshold_mm->mm == 20);
  // A file with raw thresholds gets them back as written.
  auto raw = test::paper_like_model();
  raw.params.object_threshold = 321;
  CHECK(raw_params(raw, e).object_threshold == 321);
  CHECK(raw_params(raw, k).presence_threshold == raw.params.presence_threshold);
}

TEST_CASE("a distance where the curve reads 0 is refused, naming the place and the robot") {
  const auto e = shipped("e-puck"), k = shipped("khepera");
  const auto m = with_mm(20, 80);  // 80 mm: the Khepera reads 100, the e-puck 0 from 70 mm
  CHECK_NOTHROW(raw_params(m, k));
  try {
    (void)raw_params(m, e);
    FAIL("no error");
  } catch (const proximity_level_error& x) {
    CHECK(std::string(x.what()) ==
          "fixture.sbs:8:24: error: `presence-threshold = 80 mm` is beyond the e-puck's proximity "
          "curve, which reads 0 from 70 mm: every reading would be at or above it (give a distance "
          "under 70 mm) [proximity-range]");
  }
  CHECK_THROWS_AS(controller(test::compile_model(m), e), proximity_level_error);
  // As diagnostics: a note per level, the one beyond with the severity asked for.
  auto ds = threshold_diagnostics(m, e, true, severity::warning);
  REQUIRE(ds.size() == 2);
  CHECK(ds[0].severity == severity::note);
  CHECK(ds[0].code == "proximity-level");
  CHECK(ds[0].message == "`object-threshold = 20 mm` is a raw reading of 613 on the e-puck (its proximity curve at 20 mm)");
  CHECK(ds[1].severity == severity::warning);
  CHECK(ds[1].code == "proximity-range");
  CHECK(ds[1].pos.line == 8);
  CHECK(threshold_diagnostics(m, e, false, severity::error).size() == 1);
}

TEST_CASE("the controller compares readings with its own robot's raw thresholds") {
  const auto k = shipped("khepera"), e = shipped("e-puck");
  auto rules = test::compile_model(with_mm(20, 50));
  const int fo = rules->model.find_state("forward-object");
  // 500 counts ahead: above the Khepera's 450 (20 mm), below the e-puck's 613 (20 mm).
  auto states_on = [&](const robot_model& body) {
    controller c(rules, body);
    test::scripted_robot r;
    r.scene = [](int, sensor_frame& f) { f.proximity[2] = 500; };
    return run_cycle(r, c).states;
  };
  CHECK((states_on(k) >> fo & 1u) == 1u);
  CHECK((states_on(e) >> fo & 1u) == 0u);
  CHECK(controller(rules, e).params().object_threshold == 613);
}

TEST_CASE("wheel speeds: saturated at the body's top speed, a Khepera's unchanged") {
  auto m = test::paper_like_model();
  m.actions[0].steps[0].left_mm_s = 300;
  m.actions[0].steps[0].right_mm_s = -300;
  auto rules = test::compile_model(m);
  const auto k = shipped("khepera"), e = shipped("e-puck");
  auto first_command = [&](const robot_model& body) {
    controller c(rules, body);
    test::scripted_robot r;
    return run_cycle(r, c).command;
  };
  CHECK(first_command(k).left_mm_s == 300);  // the default action, go-ahead
  CHECK(first_command(k).right_mm_s == -300);
  CHECK(first_command(e).left_mm_s == doctest::Approx(128.8));
  CHECK(first_command(e).right_mm_s == doctest::Approx(-128.8));
  CHECK(e.saturate(1e9) == doctest::Approx(128.8));
  CHECK(e.saturate(std::nan("")) == 0);
}

TEST_CASE("speed_diagnostics: a warning per step above the top speed, naming both and the place") {
  auto out = compile_source(
      "sensors { forward = 1 2 3 4 }\nstates { a = object(forward) }\n"
      "actions {\n  go = drive(300 mm/s, 100 mm/s)\n  spin = turn(90 deg, 150 mm/s)\n  slow = drive(100 mm/s, 100 mm/s)\n}\n"
      "situations { S1 = M -> A-1  S2 = not M -> A-1 }\nsbs A-1 { B-1: if a then spin  B-2: if not a then slow }\ndefault go\n",
      "t.sbs");
  REQUIRE(out.rules);
  auto ds = speed_diagnostics(out.rules->model, shipped("e-puck"));
  REQUIRE(ds.size() == 2);
  CHECK(ds[0].code == "speed-limit");
  CHECK(ds[0].severity == severity::warning);
  CHECK(ds[0].subject == "go");
  CHECK(ds[0].pos.line == 4);
  CHECK(ds[0].pos.column == 8);
  CHECK(ds[0].message == "`go` drives a wheel at 300 mm/s, above the e-puck's top speed of 128.8 mm/s: it runs at 128.8 mm/s there");
  CHECK(ds[1].subject == "spin");
  CHECK(ds[1].message.find("turns a wheel at 150 mm/s") != std::string::npos);
  CHECK(speed_diagnostics(out.rules->model, shipped("khepera")).empty());  // 1016 mm/s
}

TEST_CASE("reading_diagnostics: raw levels no reading reaches (or every reading does), at the value") {
  const std::string head = "sensors { forward = 1 2 3 4 }\nstates {\n  a = object(forward)\n  r = robot(forward)\n}\n"
                           "actions { go = drive(100 mm/s, 100 mm/s) }\n";
  const std::string tail = "situations { S1 = M -> A-1  S2 = not M -> A-1 }\nsbs A-1 { B-1: if a and r then go }\ndefault go\n";
  const std::string text = head + "recognizer {\n  object-threshold = 99999\n  presence-threshold = 5000\n}\n" + tail;
  auto out = compile_source(text, "t.sbs");
  REQUIRE(out.rules);
  auto k = reading_diagnostics(out.rules->model, shipped("khepera"), text);
  REQUIRE(k.size() == 2);
  CHECK(k[0].code == "sensor-range");
  CHECK(k[0].severity == severity::warning);
  CHECK(k[0].subject == "object-threshold");
  CHECK(k[0].pos.line == 8);
  CHECK(k[0].pos.column == 22);
  CHECK(k[0].message == "`object-threshold = 99999` is above the khepera's largest reading, 1023: no reading reaches it, "
                        "so `a` never holds (and no push is ever felt: T never holds)");
  CHECK(k[1].subject == "presence-threshold");
  CHECK(k[1].pos.line == 9);
  CHECK(k[1].message.find("above the khepera's largest reading, 1023") != std::string::npos);
  CHECK(k[1].message.find("`r` never holds") != std::string::npos);
  // 5000 is above the e-puck's 4095 too; 99999 of course.
  CHECK(reading_diagnostics(out.rules->model, shipped("e-puck"), text).size() == 2);
  // 2000 fits the e-puck's 12 bits, not the Khepera's 10.
  auto mid = compile_source(head + "recognizer {\n  presence-threshold = 2000\n}\n" + tail, "t.sbs");
  REQUIRE(mid.rules);
  CHECK(reading_diagnostics(mid.rules->model, shipped("khepera"), "").size() == 1);
  CHECK(reading_diagnostics(mid.rules->model, shipped("e-puck"), "").empty());
  // Always: a level of 0 is reached by every reading.
  auto zero = compile_source(head + "recognizer {\n  object-threshold = 0\n}\n" + tail, "t.sbs");
  REQUIRE(zero.rules);
  auto z = reading_diagnostics(zero.rules->model, shipped("khepera"), "");
  REQUIRE(z.size() == 1);
  CHECK(z[0].message.find("is reached by every reading of the khepera (0..1023)") != std::string::npos);
  CHECK(z[0].message.find("`a` always holds") != std::string::npos);
  // Change levels, and the paper's own values: nothing to say.
  auto change = compile_source(head + "recognizer {\n  change-threshold = 1024\n  light-change-threshold = 2000\n}\n" + tail, "t.sbs");
  REQUIRE(change.rules);
  CHECK(reading_diagnostics(change.rules->model, shipped("khepera"), "").size() == 2);
  auto paper = compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(paper.rules);
  CHECK(reading_diagnostics(paper.rules->model, shipped("khepera"), "").empty());
  CHECK(reading_diagnostics(paper.rules->model, shipped("e-puck"), "").empty());
}

TEST_CASE("the paper's file: the same raw parameters on the Khepera, no mm anywhere") {
  auto out = compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(out.rules);
  const auto& p = out.rules->model.params;
  CHECK_FALSE(p.object_threshold_mm);
  CHECK_FALSE(p.presence_threshold_mm);
  auto pk = raw_params(out.rules->model, shipped("khepera"));
  CHECK(pk.object_threshold == p.object_threshold);
  CHECK(pk.presence_threshold == 150);
  CHECK(proximity_levels(p, shipped("e-puck")).empty());
}
