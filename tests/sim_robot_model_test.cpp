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
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "robot_process.hpp"
#include "sim/box2d_overrides.hpp"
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

TEST_CASE("Box2D's calls reach this project's overrides (a static or other Box2D is loud)") {
  // sim/box2d_overrides.cpp replaces b2DynamicTree::MoveProxy, b2Timer,
  // b2ContactManager::FindNewContacts and b2FrictionJoint::SolveVelocityConstraints; each
  // counts the calls Box2D makes to it. A moving robot moves its broad-phase proxy, every
  // b2World::Step times itself and looks for new contacts, and solves the robot's wheel joints
  // (two, each velocity iteration of each step): if the library called its own definitions,
  // nothing counts, and a robot's wheels would hold sideways only with their traction. (A robot
  // in the open moves outside the solver by default: here every robot is solved.)
  auto scen = sim::parse_scenario("[physics]\nrobots_outside_solver = 0\n[[robots]]\nx_mm = 550\ny_mm = 450\nheading_deg = 0\n", "o.toml");
  sim::world w(scen, 1);
  const auto before = sim::box2d_override_calls();
  w.robot(0).set_wheel_speeds(200, 200);
  for (int i = 0; i < 10; ++i) w.step();
  const auto after = sim::box2d_override_calls();
  CHECK(after.move_proxy > before.move_proxy);
  CHECK(after.muted_timer > before.muted_timer);
  CHECK(after.find_new_contacts > before.find_new_contacts);
  const long steps = 10 * scen.physics.steps_per_cycle();
  CHECK(after.wheel_solve - before.wheel_solve == 2 * steps * scen.physics.velocity_iterations);
  // Each step: both wheel joints prepared, with the bodies' rotations from their transforms
  // (none computed: every angle the solver starts from is the body's own), the drive placed
  // on the robot, and the robot and its drive re-filed without a rotation.
  CHECK(after.friction_init - before.friction_init == 2 * steps);
  CHECK(after.friction_init_turned == before.friction_init_turned);
  CHECK(after.place_drive_body - before.place_drive_body == steps);
  CHECK(after.synchronize_fixtures - before.synchronize_fixtures == 2 * steps);
  CHECK(after.synchronize_unturned - before.synchronize_unturned == steps);
}

TEST_CASE("a box2d_step_timer counts the time of the steps of its thread's worlds, the innermost only") {
  auto scen = sim::parse_scenario("[[robots]]\ncount = 4\n[[boxes]]\nkind = \"heavy\"\n", "timed.toml");
  const auto before = cycle_hashes(scen, 3, 20, [](int, std::size_t) { return std::array<double, 2>{300, 250}; });
  sim::box2d_step_timer outer;
  CHECK(sim::box2d_step_timer::current() == &outer);
  double inner_s = 0;
  {
    sim::box2d_step_timer inner;
    // Timed, the run is the same.
    CHECK(cycle_hashes(scen, 3, 20, [](int, std::size_t) { return std::array<double, 2>{300, 250}; }) == before);
    inner_s = inner.seconds();
  }
  CHECK(inner_s > 0);
  CHECK(outer.seconds() == 0);
  CHECK(sim::box2d_step_timer::current() == &outer);
  cycle_hashes(scen, 3, 5, [](int, std::size_t) { return std::array<double, 2>{300, 250}; });
  CHECK(outer.seconds() > 0);
}

TEST_CASE("the overrides that save work give Box2D's own numbers (the same run, bit for bit)") {
  // The friction joints' preparation, the re-filing of bodies after a step, the wheel's short
  // solve and the drive's placement skip work Box2D 2.4.1 does; under box2d_reference_scope
  // they do it Box2D's way (the library's own definitions). Robots into boxes, walls and each
  // other, boxes turning: the state hash after every cycle must be the same, with robots
  // outside the solver and with every robot solved.
  for (const int outside : {1, 0}) {
    CAPTURE(outside);
    auto scen = sim::parse_scenario(fmt::format(R"([physics]
robots_outside_solver = {}
[arena]
width_mm = 1200
height_mm = 900
[[robots]]
count = 24
[[boxes]]
kind = "light"
count = 4
[[boxes]]
kind = "heavy"
count = 2
)",
                                                outside),
                                    "reference.toml");
    auto run = [&](bool reference) {
      std::optional<sim::box2d_reference_scope> scope;
      if (reference) scope.emplace();
      return cycle_hashes(scen, 11, 150, [](int c, std::size_t i) {
        const double s = (static_cast<std::size_t>(c) / 20 + i) % 4 == 0 ? -300 : 400;
        return std::array<double, 2>{s, (i % 3 == 0) ? s : 0.6 * s};
      });
    };
    const auto c0 = sim::box2d_override_calls();
    const auto fast = run(false);
    const auto c1 = sim::box2d_override_calls();
    const auto reference = run(true);
    CHECK(c1.synchronize_unturned > c0.synchronize_unturned);
    CHECK(c1.friction_init_turned == c0.friction_init_turned);
    REQUIRE(fast.size() == reference.size());
    std::size_t first_differing = fast.size();
    for (std::size_t k = 0; k < fast.size() && first_differing == fast.size(); ++k)
      if (fast[k] != reference[k]) first_differing = k;
    CHECK(first_differing == fast.size());
  }
}

TEST_CASE("the pair search from a grid files Box2D's pairs in the tree's order (the same run)") {
  // Robots driving at full speed into each other, boxes and the walls, reversing now and then:
  // many new contacts every cycle. Box2D's own tree queries, the grid on every search and the
  // automatic choice (grid when many proxies moved) must give the same state hash every cycle.
  auto scen = sim::parse_scenario(R"(
[arena]
width_mm = 1800
height_mm = 1500
[[robots]]
count = 120
[[boxes]]
kind = "light"
count = 10
[[boxes]]
kind = "heavy"
count = 5
)",
                                  "grid.toml");
  auto run = [&](sim::box2d_pair_search how) {
    sim::box2d_pair_search_scope scope(how);
    return cycle_hashes(scen, 7, 60, [](int c, std::size_t i) {
      const double s = (static_cast<std::size_t>(c) / 10 + i) % 3 == 0 ? -1016 : 1016;
      return std::array<double, 2>{s, (i % 2 == 0) ? s : 0.8 * s};
    });
  };
  const auto c0 = sim::box2d_override_calls();
  const auto tree = run(sim::box2d_pair_search::tree);
  const auto c1 = sim::box2d_override_calls();
  const auto grid = run(sim::box2d_pair_search::grid);
  const auto c2 = sim::box2d_override_calls();
  const auto automatic = run(sim::box2d_pair_search::automatic);
  const auto c3 = sim::box2d_override_calls();
  CHECK(c1.grid_pair_search == c0.grid_pair_search);  // the tree only
  // Box2D searches new pairs at least once every step: 60 cycles of whole steps.
  const long steps = 60 * scen.physics.steps_per_cycle();
  CHECK(c1.find_new_contacts - c0.find_new_contacts >= steps);
  CHECK(c2.grid_pair_search - c1.grid_pair_search == c2.find_new_contacts - c1.find_new_contacts);  // the grid only
  // The automatic run took both ways (else its comparison below would repeat one of the others).
  const long automatic_grid = static_cast<long>(c3.grid_pair_search - c2.grid_pair_search);
  CHECK(automatic_grid > 0);
  CHECK(automatic_grid < static_cast<long>(c3.find_new_contacts - c2.find_new_contacts));
  CHECK(grid == tree);
  CHECK(automatic == tree);
}
