// How the emulator steps a world (sim/emulation.hpp), alone: the step, its bounds, every model.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "sim/emulation.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {
scenario with_text(const std::string& extra) {
  return parse_scenario("[[robots]]\nx_mm = 300\ny_mm = 450\n" + extra, "t.toml");
}
scenario shipped(const std::string& rel) {
  return load_scenario(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/" + rel);
}
}  // namespace

TEST_CASE("by default the world steps 10 ms, in whole Box2D steps of at most step_s") {
  auto s = with_text("");
  REQUIRE(s.physics.robot.control_cycle_s == doctest::Approx(0.1));
  CHECK(step_for_emulation(s) == doctest::Approx(0.01));
  CHECK(s.physics.robot.control_cycle_s == doctest::Approx(0.01));
  CHECK(s.physics.step_s == doctest::Approx(0.01));  // 0.0125 s is longer than the step: one of 10 ms
  auto t = with_text("[physics]\nstep_s = 0.004\ncontrol_cycle_s = 0.1\n");
  CHECK(step_for_emulation(t, 0.03) == doctest::Approx(0.03));
  CHECK(t.physics.step_s == doctest::Approx(0.00375));  // 0.03 / ceil(7.5): 8 steps of at most 4 ms
  CHECK(t.physics.steps_per_cycle() == 8);
  world w(t, 1);  // the world takes what it made
  CHECK(w.cycle_s() == doctest::Approx(0.03));
}

TEST_CASE("every model of the scenario takes the step: an e-puck scenario's own model too") {
  auto s = shipped("e-puck/s1.toml");
  REQUIRE(s.models.count("e-puck") == 1);
  step_for_emulation(s);
  CHECK(s.physics.robot.control_cycle_s == doctest::Approx(0.01));
  CHECK(s.models.at("e-puck").control_cycle_s == doctest::Approx(0.01));
  world w(s, 1);  // once refused: "robot model 'e-puck' has a 0.1 s control cycle, the scenario 0.01 s"
  CHECK(w.cycle_s() == doctest::Approx(0.01));
  CHECK(w.model(0).name == "e-puck");
}

TEST_CASE("a control cycle shorter than 10 ms is the default step itself") {
  auto s = with_text("[physics]\ncontrol_cycle_s = 0.005\nstep_s = 0.001\n");
  CHECK(step_for_emulation(s) == doctest::Approx(0.005));
  CHECK(s.physics.robot.control_cycle_s == doctest::Approx(0.005));
  CHECK(s.physics.step_s == doctest::Approx(0.001));
}

TEST_CASE("the step's bounds: physics.step_s's own range, and at most the control cycle") {
  auto s = with_text("");
  CHECK_THROWS_WITH_AS(step_for_emulation(s, 1e-6), "0.001 ms is below 0.01 ms, the least physics.step_s",
                       emulated_step_error);
  CHECK_THROWS_WITH_AS(step_for_emulation(s, 0.2), "200 ms is above the scenario's control cycle (100 ms)",
                       emulated_step_error);
  CHECK_THROWS_AS(step_for_emulation(s, std::nan("")), emulated_step_error);
  CHECK(s.physics.robot.control_cycle_s == doctest::Approx(0.1));  // a refused step changes nothing
  CHECK(step_for_emulation(s, 1e-5) == doctest::Approx(1e-5));     // the least step_s is allowed
  const auto range = physics_key_range("step_s");
  REQUIRE(range);
  CHECK(range->first == doctest::Approx(1e-5));
  CHECK(range->second == doctest::Approx(10));
  CHECK_FALSE(physics_key_range("no_such_key"));
}

TEST_CASE("a step of the whole cycle changes nothing; a robot with no speed step is refused") {
  auto s = with_text("");
  const double box2d = s.physics.step_s;
  CHECK(step_for_emulation(s, 0.1) == doctest::Approx(0.1));
  CHECK(s.physics.step_s == box2d);
  auto q = with_text("[physics]\nspeed_quantum_mm_s = 0\n");
  CHECK_THROWS_WITH_AS(step_for_emulation(q), doctest::Contains("key 'physics.speed_quantum_mm_s'"), scenario_error);
}
