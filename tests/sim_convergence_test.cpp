// The simulator's answer must not depend on its Box2D step (docs/simulator.md): fixed scenes with
// every noise off, each observable measured at steps of 50 ms down to 0.5 ms. The shipped step
// must be within tolerance of the 0.5 ms answer, and 1 ms and 0.5 ms within the same tolerance
// of each other (the answer has settled); the shipped sub-step while robots are solved
// (physics.solved_step_s) must give the answer of half of it. The table this prints is
// docs/simulator.md's.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

/// What an observable is and how close two steps must agree: mm and deg within 2% or 1 mm /
/// 2 deg; at_mm (where a body ends, a coordinate) within 1 mm whatever its size.
enum class unit { mm, deg, at_mm };

struct scene {
  std::string name;      ///< as the docs' table names it
  std::string bodies;    ///< [[robots]] / [[boxes]] tables, fixed poses
  double seconds;        ///< how long the wheels run
  std::vector<std::array<double, 2>> wheels;  ///< each robot's command, mm/s (left, right)
  unit u;
  /// The observable, read from the world at the end.
  std::function<double(world&)> measure;
};

/// Runs `sc` with Box2D steps of `step_s` (sub-steps of `solved_step_s` while a robot is
/// solved) and returns its observable; `free_cycles` (if given) gets the robot-cycles that
/// moved outside Box2D's solver.
double run(const scene& sc, double step_s, int outside_solver = 1, std::size_t* free_cycles = nullptr,
           double solved_step_s = physics_params{}.solved_step_s) {
  const std::string text = fmt::format(
      "time_limit_s = 100\n[physics]\nstep_s = {}\nsolved_step_s = {}\nrobots_outside_solver = {}\n"
      "wheel_speed_noise_relative = 0\nproximity_noise_sd = 0\nlight_noise_relative = 0\n{}",
      step_s, solved_step_s, outside_solver, sc.bodies);
  const scenario s = parse_scenario(text, "convergence.toml");
  world w(s, 1);
  const int cycles = static_cast<int>(std::lround(sc.seconds / w.cycle_s()));
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < w.robot_count(); ++i) w.robot(i).set_wheel_speeds(sc.wheels[i][0], sc.wheels[i][1]);
    w.step();
  }
  if (free_cycles) *free_cycles = w.free_robot_cycles();
  return sc.measure(w);
}

std::string robot(double x, double y, double heading) {
  return fmt::format("[[robots]]\nx_mm = {}\ny_mm = {}\nheading_deg = {}\n", x, y, heading);
}
std::string box(const char* kind, double x, double y) {
  return fmt::format("[[boxes]]\nkind = \"{}\"\nx_mm = {}\ny_mm = {}\n", kind, x, y);
}

/// Where robots touch and slide: a robot pushing the light box off its axis (the box turns and
/// slides along the robot's front), from a gap (an impact) and from touching it; a robot
/// sliding along a wall; two robots on the heavy box off its centre. Each observable is where
/// a body ends, within 1 mm.
std::vector<scene> sliding_scenes() {
  const double r = 27.5;  // the Khepera's radius, mm
  std::vector<scene> out;
  auto box_at = [](bool y) {
    return [y](world& w) { return y ? w.box_pose(0).y_mm : w.box_pose(0).x_mm; };
  };
  for (double start : {300.0, 337.4})  // 37.5 mm from the box's face; touching it
    for (double off : {0.0, 10.0, 20.0, 30.0}) {
      if (start > 300 && (off == 0 || off == 20)) continue;
      for (bool y : {false, true})
        out.push_back({fmt::format("light box pushed {:.0f} mm off its axis from {}: box {} after 3 s", off,
                                   start > 300 ? "touching" : "37.5 mm", y ? "y" : "x"),
                       robot(start, 450, 0) + box("light", 400, 450 + off), 3.0, {{200, 200}}, unit::at_mm,
                       box_at(y)});
    }
  for (double heading : {10.0, 20.0})
    out.push_back({fmt::format("slides along a wall {:.0f} deg into it at 300 mm/s: robot y after 3 s", heading),
                   robot(1100 - r - 15, 300, heading), 3.0, {{300, 300}}, unit::at_mm,
                   [](world& w) { return w.robot_pose(0).y_mm; }});
  // Both robots 30 mm toward one end of the box's long face (their mean y): it turns as they push.
  const std::string pair = robot(300 - 45 - r - 2, 440, 0) + robot(300 - 45 - r - 2, 520, 0) + box("heavy", 300, 450);
  out.push_back({"two robots on the heavy box 30 mm off its centre: box x after 3 s", pair, 3.0,
                 {{200, 200}, {200, 200}}, unit::at_mm, [](world& w) { return w.box_pose(0).x_mm; }});
  out.push_back({"two robots on the heavy box 30 mm off its centre: box y after 3 s", pair, 3.0,
                 {{200, 200}, {200, 200}}, unit::at_mm, [](world& w) { return w.box_pose(0).y_mm; }});
  out.push_back({"two robots on the heavy box 30 mm off its centre: box deg after 3 s", pair, 3.0,
                 {{200, 200}, {200, 200}}, unit::deg, [](world& w) { return w.box_pose(0).heading_deg; }});
  return out;
}

/// The scenes of docs/simulator.md's convergence test.
std::vector<scene> scenes() {
  const double r = 27.5;  // the Khepera's radius, mm
  std::vector<scene> all = {
      {"acceleration from rest: mm in 1 s at 300 mm/s", robot(200, 450, 0), 1.0, {{300, 300}}, unit::mm,
       [](world& w) { return w.robot_pose(0).x_mm - 200; }},
      {"spin in place at 48 mm/s: deg in 1 s", robot(550, 450, 0), 1.0, {{-48, 48}}, unit::deg,
       [](world& w) { return w.robot_pose(0).heading_deg; }},
      {"pressed into a wall at 30 deg: heading after 2 s", robot(1100 - r - 15, 450, 30), 2.0, {{300, 300}}, unit::deg,
       [](world& w) { return w.robot_pose(0).heading_deg; }},
      {"pressed into a wall at 30 deg: mm slid along it in 2 s", robot(1100 - r - 15, 450, 30), 2.0, {{300, 300}},
       unit::mm, [](world& w) { return w.robot_pose(0).y_mm - 450; }},
      {"one robot pushes a light box: box mm in 3 s at 200 mm/s", robot(300, 450, 0) + box("light", 400, 455), 3.0,
       {{200, 200}}, unit::mm, [](world& w) { return w.box_pose(0).x_mm - 400; }},
      {"one robot pushes a light box: box deg after 3 s", robot(300, 450, 0) + box("light", 400, 455), 3.0,
       {{200, 200}}, unit::deg, [](world& w) { return w.box_pose(0).heading_deg; }},
      {"two robots push the heavy box: box mm in 3 s at 200 mm/s",
       robot(500 - 45 - r - 2, 410, 0) + robot(500 - 45 - r - 2, 490, 0) + box("heavy", 500, 450), 3.0,
       {{200, 200}, {200, 200}}, unit::mm, [](world& w) { return w.box_pose(0).x_mm - 500; }},
      // Starts touching it: an impact would move the box a few mm, which is not the question.
      {"one robot against the heavy box: box mm in 3 s", robot(500 - 45 - r, 450, 0) + box("heavy", 500, 450), 3.0,
       {{300, 300}}, unit::mm, [](world& w) { return w.box_pose(0).x_mm - 500; }},
      // A wedge: its tyres hold sideways while its motors push, which must not add up to more
      // than the box's table friction.
      {"one robot at 30 deg against the heavy box: box mm in 5 s", robot(500, 450 - 85 - r - 0.5, 30) + box("heavy", 500, 450),
       5.0, {{60, 60}}, unit::mm, [](world& w) { return w.box_pose(0).y_mm - 450; }},
      {"one robot at 30 deg against the heavy box: its heading after 5 s", robot(500, 450 - 85 - r - 0.5, 30) + box("heavy", 500, 450),
       5.0, {{60, 60}}, unit::deg, [](world& w) { return w.robot_pose(0).heading_deg; }},
      // Arcs in the open: after the first cycles (the wheels' push capped) the robot moves
      // outside Box2D's solver (physics.robots_outside_solver), which must not change where it goes.
      {"an arc in the open at 150 / 250 mm/s: mm from the start in 3 s", robot(300, 300, 0), 3.0, {{150, 250}},
       unit::mm, [](world& w) { return std::hypot(w.robot_pose(0).x_mm - 300, w.robot_pose(0).y_mm - 300); }},
      {"an arc in the open at 150 / 250 mm/s: heading after 3 s", robot(300, 300, 0), 3.0, {{150, 250}}, unit::deg,
       [](world& w) { return w.robot_pose(0).heading_deg; }},
      {"head-on, 10 mm off centre: where r1 stops, mm", robot(400, 445, 0) + robot(600, 455, 180), 2.0,
       {{200, 200}, {200, 200}}, unit::mm, [](world& w) { return w.robot_pose(0).x_mm; }},
      {"head-on, 10 mm off centre: r1 heading after 2 s", robot(400, 445, 0) + robot(600, 455, 180), 2.0,
       {{200, 200}, {200, 200}}, unit::deg, [](world& w) { return w.robot_pose(0).heading_deg; }},
  };
  for (auto& sc : sliding_scenes()) all.push_back(std::move(sc));
  return all;
}

/// Within tolerance: 2% of the reference, or 1 mm / 2 deg, whichever is larger.
bool agree(double a, double reference, unit u) {
  if (u == unit::at_mm) return std::abs(a - reference) <= 1.0;
  const double floor = u == unit::mm ? 1.0 : 2.0;
  return std::abs(a - reference) <= std::max(0.02 * std::abs(reference), floor);
}

}  // namespace

TEST_CASE("every observable converges as the step shrinks, and the shipped step is within tolerance") {
  const double shipped = physics_params{}.step_s;
  const std::vector<double> steps{0.05, 0.02, 0.0125, 0.01, 0.005, 0.002, 0.001, 0.0005};
  std::string table = "| scene | shipped |";
  for (double h : steps) table += fmt::format(" {:g} ms |", h * 1000);
  table += "\n|---|---|";
  for (std::size_t i = 0; i < steps.size(); ++i) table += "---|";
  table += "\n";
  for (const auto& sc : scenes()) {
    CAPTURE(sc.name);
    std::vector<double> at;
    for (double h : steps) at.push_back(run(sc, h));
    const double ship = run(sc, shipped);
    table += fmt::format("| {} | {:.1f} |", sc.name, ship);
    for (double v : at) table += fmt::format(" {:.1f} |", v);
    table += "\n";
    const double fine = at.back(), next = at[at.size() - 2];
    CAPTURE(ship);
    CAPTURE(next);
    CAPTURE(fine);
    CHECK(agree(next, fine, sc.u));  // 1 ms and 0.5 ms: settled
    CHECK(agree(ship, fine, sc.u));  // the shipped step gives the settled answer
  }
  fmt::print("step convergence (shipped step {:g} ms):\n{}", shipped * 1000, table);
}

TEST_CASE("the sub-step while robots are solved has converged: half of it gives every answer") {
  const double shipped = physics_params{}.step_s, sub = physics_params{}.solved_step_s;
  REQUIRE(shipped / sub > 1.5);  // the shipped step is cut
  for (const auto& sc : scenes()) {
    CAPTURE(sc.name);
    const double at_sub = run(sc, shipped), at_half = run(sc, shipped, 1, nullptr, sub / 2);
    CAPTURE(at_sub);
    CAPTURE(at_half);
    CHECK(agree(at_sub, at_half, sc.u));
  }
}

TEST_CASE("moving robots that touch nothing outside the solver gives every scene's answer") {
  // physics.robots_outside_solver, 1 by default, against every robot solved by
  // Box2D every step: within the convergence tolerance at the shipped step and at 1 ms. The
  // free path must really be taken in the scenes made for it.
  for (double h : {physics_params{}.step_s, 0.001}) {
    for (const auto& sc : scenes()) {
      CAPTURE(sc.name);
      CAPTURE(h);
      std::size_t free_cycles = 0, solved_free = 0;
      const double outside = run(sc, h, 1, &free_cycles);
      const double solved = run(sc, h, 0, &solved_free);
      CAPTURE(outside);
      CAPTURE(solved);
      CHECK(agree(outside, solved, sc.u));
      CHECK(solved_free == 0);
      if (sc.name.rfind("an arc in the open", 0) == 0 || sc.name.rfind("spin in place", 0) == 0)
        CHECK(free_cycles >= 5);  // of 10 (1 s) or 30 (3 s)
    }
  }
}

TEST_CASE("the physical facts the scenes stand for") {
  // The converged answers themselves, at 0.5 ms, so that a model that converges to the wrong
  // thing fails too: one robot moves the light box, stalls against the heavy one, two move it.
  for (const auto& sc : scenes()) {
    CAPTURE(sc.name);
    const double v = run(sc, 0.0005);
    if (sc.name.rfind("one robot against the heavy box", 0) == 0) CHECK(std::abs(v) < 1);
    if (sc.name.rfind("one robot at 30 deg against the heavy box: box", 0) == 0) CHECK(std::abs(v) < 1);
    if (sc.name.rfind("two robots push the heavy box", 0) == 0) CHECK(v > 200);
    if (sc.name.rfind("one robot pushes a light box: box mm", 0) == 0) CHECK(v > 400);
    if (sc.name.rfind("acceleration from rest", 0) == 0) CHECK(v > 250);
  }
}
