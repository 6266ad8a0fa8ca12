// Robots that touch nothing move outside Box2D's solver (physics.robots_outside_solver): the clearance a robot
// keeps for the whole cycle must really keep every contact out of it, in crowded worlds with
// robots at full speed turning and reversing, and the same seed must give the same run.
// (That the free path gives the solver's answer is sim_convergence_test's.)
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/rng.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

/// Steps `cycles` cycles with every robot's wheels drawn anew every `hold` cycles (any speed up
/// to `top` mm/s, forward or back: straight, arcs and spins) and returns the state hash each cycle.
std::vector<std::uint64_t> wander(world& w, int cycles, std::uint64_t seed, double top = 300, int hold = 20) {
  rng draw(seed);
  std::vector<std::uint64_t> hashes;
  std::vector<std::array<double, 2>> wheels;
  for (int c = 0; c < cycles; ++c) {
    wheels.resize(w.robot_count());
    for (std::size_t i = 0; i < w.robot_count(); ++i)
      if ((c + i) % hold == 0) wheels[i] = {draw.uniform(-top, top), draw.uniform(-top, top)};
    for (std::size_t i = 0; i < w.robot_count(); ++i) w.robot(i).set_wheel_speeds(wheels[i][0], wheels[i][1]);
    w.step();
    hashes.push_back(w.state_hash());
  }
  return hashes;
}

}  // namespace

TEST_CASE("no contact begins while a robot moves outside the solver, in a crowd at full speed") {
  const auto scen = parse_scenario(R"(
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
                                   "crowd.toml");
  for (std::uint64_t seed : {1, 2, 3}) {
    CAPTURE(seed);
    world w(scen, seed);
    wander(w, 300, seed);
    CHECK(w.free_robot_cycles() > 120 * 300 / 10);  // the path is taken (about 16% in this crowd)
    CHECK(w.free_robot_cycles_interrupted() == 0);
    // At the speed limit, new wheel speeds every 3 cycles: the clearance grows with the speeds.
    world fast(scen, seed);
    wander(fast, 300, seed, 1016, 3);
    CHECK(fast.free_robot_cycles() > 0);
    CHECK(fast.free_robot_cycles_interrupted() == 0);
  }
}

TEST_CASE("no contact begins while a robot moves outside the solver, in the paper's S3 arena") {
  const auto scen = load_scenario(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/s3.toml");
  world w(scen, 11);
  wander(w, 3000, 11);
  CHECK(w.free_robot_cycles() > 0);
  CHECK(w.free_robot_cycles_interrupted() == 0);
}

TEST_CASE("no contact begins while a robot moves outside the solver, in a crowd where boxes come and go") {
  // Events add and remove boxes in the cycles the crowd's sensing grid is in use (over 32 bodies):
  // a robot must see a box added in that cycle, and no robot may meet a box that is gone.
  std::string text = "[arena]\nwidth_mm = 2200\nheight_mm = 1800\n[[robots]]\ncount = 90\n[[boxes]]\nkind = \"light\"\ncount = 6\n";
  // A box added every 0.5 s from 0.35 s (light and heavy in turn), each removed 1 s later.
  for (int k = 0; k < 20; ++k) {
    const double t = 0.35 + 0.5 * k;
    text += fmt::format("[[events]]\ntime_s = {}\naction = \"add_box\"\nbox = \"n{}\"\nkind = \"{}\"\n", t, k,
                        k % 2 ? "heavy" : "light");
    if (k >= 2) text += fmt::format("[[events]]\ntime_s = {}\naction = \"remove_box\"\nbox = \"n{}\"\n", t, k - 2);
  }
  const auto scen = parse_scenario(text, "boxes-come-and-go.toml");
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    CAPTURE(seed);
    world w(scen, seed);
    wander(w, 110, seed);
    CHECK(w.free_robot_cycles() > 90 * 110 / 10);
    CHECK(w.free_robot_cycles_interrupted() == 0);
  }
}

TEST_CASE("with robots outside the solver the same seed gives the same run") {
  const auto scen = parse_scenario("[[robots]]\ncount = 12\n[[boxes]]\nkind = \"light\"\ncount = 3\n", "twelve.toml");
  world a(scen, 5), b(scen, 5);
  CHECK(wander(a, 400, 9) == wander(b, 400, 9));
  CHECK(a.free_robot_cycles() > 0);
  auto solved = scen;
  solved.physics.robots_outside_solver = false;
  world c(solved, 5);
  CHECK(wander(c, 400, 9) != wander(a, 400, 9));  // the option is real (a different run)
}
