// Accuracy where robots touch and slide: a robot pushing a light box off its axis (the box slides
// along the robot's front and turns) from a gap and from touching it, a robot sliding along a
// wall, two robots on the heavy box off its centre; every noise off, run at the shipped Box2D
// step and at finer ones. Prints how far the observed body ends from the 0.5 ms step's answer,
// mm (tests/sim_convergence_test.cpp asserts 1 mm for these scenes at the shipped step). With
// --solved-step S the steps in which a robot is solved are cut into sub-steps of at most S
// (physics.solved_step_s; the shipped 2.5 ms by default, 0.0125 for none: each push then
// misses by up to 3.6 mm, half a step's change of speed times the step at each acceleration).
//
//   bench_sliding_contact_bench [--seconds S] [--solved-step S]
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

struct scene {
  std::string name;
  std::string bodies;  ///< [[robots]] / [[boxes]] tables, fixed poses
  std::array<double, 2> wheels;  ///< every robot's command, mm/s (left, right)
  bool box;  ///< the observable is the box's position (else the robot's)
};

/// Where the observed body ends after `seconds` with Box2D steps of `step_s` (sub-steps of at
/// most `solved_step_s` while a robot is solved), mm.
std::array<double, 2> run(const scene& sc, double step_s, double solved_step_s, double seconds) {
  const std::string text = fmt::format(
      "time_limit_s = 100\n[physics]\nstep_s = {}\nsolved_step_s = {}\nwheel_speed_noise_relative = 0\n"
      "proximity_noise_sd = 0\nlight_noise_relative = 0\n{}",
      step_s, solved_step_s, sc.bodies);
  world w(parse_scenario(text, "sliding.toml"), 1);
  const int cycles = static_cast<int>(std::lround(seconds / w.cycle_s()));
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < w.robot_count(); ++i) w.robot(i).set_wheel_speeds(sc.wheels[0], sc.wheels[1]);
    w.step();
  }
  const pose p = sc.box ? w.box_pose(0) : w.robot_pose(0);
  return {p.x_mm, p.y_mm};
}

std::string robot(double x, double y, double heading) {
  return fmt::format("[[robots]]\nx_mm = {}\ny_mm = {}\nheading_deg = {}\n", x, y, heading);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3, solved_step_s = physics_params{}.solved_step_s;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--solved-step" && i + 1 < argc) {
      solved_step_s = std::atof(argv[++i]);
    } else {
      fmt::print(stderr, "bench_sliding_contact_bench: unknown option '{}'\n", a);
      return 2;
    }
  }
  const double r = 27.5;  // the Khepera's radius, mm
  std::vector<scene> scenes;
  for (double start : {300.0, 337.4})  // 37.5 mm from the box's face; touching it
    for (double off : {0.0, 10.0, 20.0, 30.0})
      scenes.push_back({fmt::format("robot pushes a light box {:.0f} mm off its axis at 200 mm/s from {}: the box", off,
                                    start > 300 ? "touching" : "37.5 mm"),
                        robot(start, 450, 0) + fmt::format("[[boxes]]\nkind = \"light\"\nx_mm = 400\ny_mm = {}\n", 450 + off),
                        {200, 200}, true});
  for (double heading : {10.0, 20.0})
    scenes.push_back({fmt::format("robot slides along a wall, {:.0f} deg into it at 300 mm/s: the robot", heading),
                      robot(1100 - r - 15, 300, heading), {300, 300}, false});
  scenes.push_back({"two robots push the heavy box 30 mm off its centre at 200 mm/s: the box",
                    robot(300 - 45 - r - 2, 440, 0) + robot(300 - 45 - r - 2, 520, 0) +
                        "[[boxes]]\nkind = \"heavy\"\nx_mm = 300\ny_mm = 450\n",
                    {200, 200}, true});
  const std::vector<double> steps = {0.0125, 0.005, 0.002, 0.001, 0.0005};
  fmt::print("{} s, every noise off, sub-steps of at most {:g} ms while a robot is solved; each cell: distance from "
             "the {:g} ms step's end position, mm\n",
             seconds, solved_step_s * 1000, steps.back() * 1000);
  fmt::print("{:<88}", "scene");
  for (double s : steps) fmt::print(" {:>8}", fmt::format("{:g} ms", s * 1000));
  fmt::print("\n");
  for (const auto& sc : scenes) {
    std::vector<std::array<double, 2>> ends;
    for (double s : steps) ends.push_back(run(sc, s, solved_step_s, seconds));
    fmt::print("{:<88}", sc.name);
    for (const auto& e : ends)
      fmt::print(" {:>8.2f}", std::hypot(e[0] - ends.back()[0], e[1] - ends.back()[1]));
    fmt::print("\n");
  }
  return 0;
}
