// The one robot model (runtime/robot_model.hpp): the scenario's wheel base, cycle and speed
// step reach the world AND the controllers through the real runner, and a rule file whose
// cycle is not the world's is refused with both values.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "robot_process.hpp"
#include "sim/box2d_step_timer.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace sbs;

namespace {

std::shared_ptr<const compiled_rules> compile(const std::string& path) {
  auto out = compile_file(path);
  REQUIRE(out.rules);
  return std::make_shared<const compiled_rules>(std::move(*out.rules));
}

const std::string turn_rules = std::string(SBS_SOURCE_DIR) + "/tests/rules/turn-quarter.sbs";

// One robot alone in the middle of the table, facing +x; ideal wheels (no drift), so the turn
// is the controller's and the servo's only.
std::string alone(double wheel_base_mm, double cycle_s = 0.1) {
  return "[physics]\nwheel_base_mm = " + std::to_string(wheel_base_mm) +
         "\nrobot_diameter_mm = " + std::to_string(std::max(55.0, wheel_base_mm + 10)) +
         "\ncontrol_cycle_s = " + std::to_string(cycle_s) +
         "\nstep_s = 0.01\nwheel_speed_noise_relative = 0\n"
         "[[robots]]\nx_mm = 550\ny_mm = 450\nheading_deg = 0\n";
}

// Heading difference a - b in (-180, 180].
double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

/// The state hash after each of `cycles` cycles of a world of `scen` from `seed`, robot i's
/// wheels commanded wheels(cycle, i) (left, right, mm/s) before each cycle.
std::vector<std::uint64_t> cycle_hashes(const sim::scenario& scen, std::uint64_t seed, int cycles,
                                        const std::function<std::array<double, 2>(int, std::size_t)>& wheels) {
  sim::world w(scen, seed);
  std::vector<std::uint64_t> hashes;
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < w.robot_count(); ++i) {
      const auto lr = wheels(c, i);
      w.robot(i).set_wheel_speeds(lr[0], lr[1]);
    }
    w.step();
    hashes.push_back(w.state_hash());
  }
  return hashes;
}

}  // namespace

TEST_CASE("turn(90 deg) turns 90 deg for wheel bases of 45, 53 and 60 mm (scenario -> controller)") {
  auto rules = compile(turn_rules);
  for (double base : {45.0, 53.0, 60.0}) {
    CAPTURE(base);
    auto scen = sim::parse_scenario(alone(base), "turn.toml");
    REQUIRE(scen.physics.robot.wheel_base_mm == base);
    sim::run_options o;
    o.time_limit_s = 6;
    o.keep_paths = true;
    auto r = sim::run_scenario(rules, scen, 1, o);
    REQUIRE(r.robot_paths.size() == 1);
    const auto& path = r.robot_paths[0];
    REQUIRE(path.size() > 10);
    const double turned = wrap_deg(path.back().where.heading_deg - path.front().where.heading_deg);
    MESSAGE("wheel base " << base << " mm: turn(90 deg) turned " << turned << " deg");
    CHECK(std::abs(turned - 90) < 3);
  }
}

TEST_CASE("a rule cycle that is not the world's control cycle is an error naming both") {
  auto rules = compile(turn_rules);  // cycle = 100 ms
  auto scen = sim::parse_scenario(alone(53, 0.05), "fast.toml");
  try {
    sim::run_scenario(rules, scen, 1, {});
    FAIL("no error");
  } catch (const sim::cycle_mismatch& e) {
    const std::string m = e.what();
    CAPTURE(m);
    CHECK(m.find("cycle = 100 ms") != std::string::npos);
    CHECK(m.find("physics.control_cycle_s = 0.05 s") != std::string::npos);
  }
  // Equal cycles run.
  CHECK_NOTHROW(sim::check_cycle(*rules, sim::parse_scenario(alone(53, 0.1), "ok.toml")));
}

TEST_CASE("sbs run and sbs experiment refuse a rule cycle that is not the world's: exit 1, both values") {
  // The turn rules with `cycle = 200 ms`, on the shipped S1 (physics.control_cycle_s = 0.1).
  std::ifstream in(turn_rules);
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const auto at = t.find("cycle = 100 ms");
  REQUIRE(at != std::string::npos);
  t.replace(at, 14, "cycle = 200 ms");
  const std::string file = std::string(SBS_BINARY_DIR) + "/tests/cycle-200ms.sbs";
  std::ofstream(file) << t;
  const std::string sbs = std::string(SBS_BINARY_DIR) + "/sbs";
  const std::string s1 = std::string(SBS_SOURCE_DIR) + "/sim/scenarios/s1.toml";
  for (auto args : {std::vector<std::string>{sbs, "run", file, "--scenario", s1, "--time", "5"},
                    std::vector<std::string>{sbs, "experiment", file, "--trials", "1",
                                             "--scenarios", std::string(SBS_SOURCE_DIR) + "/sim/scenarios"}}) {
    CAPTURE(args[1]);
    test::child c(args);
    int st = c.wait(60);
    CAPTURE(c.err());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 1);
    CHECK(c.err().find("cycle = 200 ms") != std::string::npos);
    CHECK(c.err().find("physics.control_cycle_s = 0.1 s") != std::string::npos);
  }
}

TEST_CASE("the world commands the model's speeds: saturated, then whole speed steps") {
  auto scen = sim::parse_scenario("[physics]\nspeed_quantum_mm_s = 10\nmax_wheel_speed_mm_s = 500\n"
                                  "[[robots]]\nx_mm = 550\ny_mm = 450\nheading_deg = 0\n",
                                  "q.toml");
  sim::world w(scen, 1);
  w.robot(0).set_wheel_speeds(34, 9000);
  CHECK(w.wheel_command(0)[0] == 30);
  CHECK(w.wheel_command(0)[1] == 500);
  robot_model k;  // a Khepera
  CHECK(k.quantize(13) == 16);
  CHECK(k.quantize(-5000) == -1016);
  CHECK(k.quantize(std::nan("")) == 0);
}

TEST_CASE("a box2d_step_timer counts the time of the steps of its thread's worlds, the innermost only") {
  // One Box2D step a step (no sub-steps while robots are solved), so the count is exact.
  auto scen = sim::parse_scenario("[physics]\nsolved_step_s = 0.0125\n[[robots]]\ncount = 4\n[[boxes]]\nkind = \"heavy\"\n",
                                  "timed.toml");
  REQUIRE(scen.physics.solved_substeps() == 1);
  const auto before = cycle_hashes(scen, 3, 20, [](int, std::size_t) { return std::array<double, 2>{300, 250}; });
  sim::box2d_step_timer outer;
  CHECK(sim::box2d_step_timer::current() == &outer);
  double inner_s = 0, inner_cpu_s = 0;
  {
    sim::box2d_step_timer inner;
    // Timed, the run is the same.
    CHECK(cycle_hashes(scen, 3, 20, [](int, std::size_t) { return std::array<double, 2>{300, 250}; }) == before);
    inner_s = inner.seconds();
    inner_cpu_s = inner.cpu_seconds();
    CHECK(inner.steps() == 20 * scen.physics.steps_per_cycle());
  }
  CHECK(inner_s > 0);
  CHECK(inner_cpu_s > 0);  // 10 of the 160 steps sampled
  CHECK(outer.seconds() == 0);
  CHECK(outer.cpu_seconds() == 0);
  CHECK(outer.steps() == 0);
  CHECK(sim::box2d_step_timer::current() == &outer);
  cycle_hashes(scen, 3, 5, [](int, std::size_t) { return std::array<double, 2>{300, 250}; });
  CHECK(outer.seconds() > 0);
  CHECK(outer.steps() == 5 * scen.physics.steps_per_cycle());
}

TEST_CASE("near another robot: within the observing robot's own model's reach (Khepera 50 mm, e-puck 35)") {
  // Three still pairs 42 mm apart edge to edge, between the two reaches: two Kheperas, two
  // e-pucks, a Khepera and an e-puck.
  const double gap = 42;
  const std::string dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  auto robot = [](const std::string& name, const char* model, double x, double y) {
    return fmt::format("[[robots]]\nname = \"{}\"\nmodel = \"{}\"\nx_mm = {}\ny_mm = {}\nheading_deg = 90\n", name,
                       model, x, y);
  };
  const std::string text = "[physics]\nwheel_speed_noise_relative = 0\n" +
                           robot("k1", "khepera", 200, 200) + robot("k2", "khepera", 200 + 55 + gap, 200) +
                           robot("e1", "e-puck", 200, 500) + robot("e2", "e-puck", 200 + 70 + gap, 500) +
                           robot("k3", "khepera", 650, 350) + robot("e3", "e-puck", 650 + 27.5 + 35 + gap, 350);
  const auto scen = sim::parse_scenario(text, dir + "/reach.toml", dir);
  sim::run_options o;
  o.time_limit_s = 2;
  o.stop_at_success = false;
  const auto r = sim::run_scenario(compile(std::string(SBS_SOURCE_DIR) + "/tests/rules/stand-still.sbs"), scen, 1, o);
  REQUIRE(r.robots.size() == 6);
  const long cycles = 20;
  for (const auto& s : r.robots) {
    CAPTURE(s.name);
    const bool khepera = s.model == "khepera";
    CHECK(s.near_cycles == (khepera ? cycles : 0));
    CHECK(s.still_cycles > 0);
  }
  // The reach is the model file's: the same e-puck pair with a reach of 45 mm is near.
  const sim::scenario wider = [&] {
    auto s = scen;
    for (auto& [name, m] : s.models)
      if (m.name == "e-puck") m.proximity_reach_mm = 45;
    return s;
  }();
  const auto r45 = sim::run_scenario(compile(std::string(SBS_SOURCE_DIR) + "/tests/rules/stand-still.sbs"), wider, 1, o);
  CHECK(r45.robots[2].near_cycles == cycles);
  CHECK(r45.robots[3].near_cycles == cycles);
  CHECK(r45.robots[5].near_cycles == cycles);  // e3 sees the Khepera 42 mm away
  CHECK(r45.robots[0].near_cycles == cycles);
}
