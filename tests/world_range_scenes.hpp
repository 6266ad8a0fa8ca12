#pragma once
// The scenes of docs/simulator.md's "What the world's uncertain parameters do", shared by their
// checks (tests/sim_world_ranges_test.cpp) and the scans that found the tables
// (bench/world_ranges_bench.cpp): the shipped Khepera (robots/khepera.toml) and the shipped
// [physics] defaults, every noise off. SBS_SOURCE_DIR names the source tree.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "lang/model.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace sbs::sim::world_range_scenes {

/// The pushers' command, mm/s on both wheels (an ordinary forward push).
constexpr double push_mm_s = 100;

/// The shipped Khepera (robots/khepera.toml, as a scenario names it) with the shipped [physics]
/// defaults, ideal wheels, `bodies` ([[robots]] / [[boxes]] tables) and `overrides` applied as
/// `--physics KEY=VALUE` flags are.
inline scenario shipped(const std::string& bodies, const std::vector<physics_override>& overrides = {}) {
  scenario s = parse_scenario("model = \"khepera\"\ntime_limit_s = 100\n[physics]\nwheel_speed_noise_relative = 0\n"
                              "proximity_noise_sd = 0\nlight_noise_relative = 0\n" + bodies,
                              "ranges.toml", SBS_SOURCE_DIR);
  apply_physics_overrides(s, overrides);
  return s;
}

inline std::string robot(double x, double y, double heading) {
  return fmt::format("[[robots]]\nx_mm = {}\ny_mm = {}\nheading_deg = {}\n", x, y, heading);
}

/// The shipped physics (a scenario must place a robot to load).
inline physics_params shipped_physics() { return shipped(robot(100, 100, 0)).physics; }

/// The heavy box's centre, mm, and the side of it the robots push (its -x face).
constexpr double box_x = 500, box_y = 450;

/// `n` robots side by side, touching the heavy box's -x face head-on, centres spread over the
/// face (2: 80 mm apart; 3 and 4: the outer ones 1 mm inside its ends); `mass_g` sets
/// heavy_box_mass_g. Returns how far the box moved in `seconds` of a straight push, mm.
inline double heavy_push_mm(int n, double mass_g, std::vector<physics_override> overrides = {}, double seconds = 5) {
  const physics_params base = shipped_physics();
  const double r = base.robot.body_radius_mm();
  const double face_x = box_x - base.heavy_box_size_x_mm / 2;
  const double half_span = std::min(40.0 * (n - 1), base.heavy_box_size_y_mm / 2 - 1);
  std::string bodies;
  for (int k = 0; k < n; ++k)
    bodies += robot(face_x - r, n == 1 ? box_y : box_y - half_span + k * 2 * half_span / (n - 1), 0);
  bodies += fmt::format("[[boxes]]\nkind = \"heavy\"\nx_mm = {}\ny_mm = {}\n", box_x, box_y);
  overrides.push_back({"heavy_box_mass_g", fmt::format("{}", mass_g)});
  world w(shipped(bodies, overrides), 1);
  const int cycles = static_cast<int>(std::lround(seconds / w.cycle_s()));
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < w.robot_count(); ++i) w.robot(i).set_wheel_speeds(push_mm_s, push_mm_s);
    w.step();
  }
  return std::hypot(w.box_pose(0).x_mm - box_x, w.box_pose(0).y_mm - box_y);
}

/// The brief's two readings of a push: the box stays (under 5 mm in 5 s) or moves (over 50 mm).
constexpr double stall_mm = 5, moved_mm = 50;

/// What one robot pressed into an unmovable thing did over the measured 2 s.
struct press {
  double wheel_mm[2] = {0, 0};  ///< each wheel's travel, mm (encoders)
  int still_cycles = 0;         ///< cycles in which both wheels were still as the recognizer reads them
  int cycles = 0;               ///< cycles measured
  double slid_mm = 0;           ///< how far the robot's centre moved
  double turned_deg = 0;        ///< how far its heading turned
  double box_mm = 0;            ///< how far the box moved in the whole 5 s (box scenes)
  double end_angle_deg = 0;     ///< its heading's angle to the normal at the end, deg
  double still_from_s = -1;     ///< from when on its wheels were still to the end, s from the start (-1: not at the end)
  /// AS-2: every measured cycle both wheels still (the recognizer's stall threshold).
  bool stopped() const { return still_cycles == cycles; }
};

/// What it is pressed into.
enum class target { wall, heavy_box };

/// One robot driven forward at `angle_deg` to the normal of the bottom wall or of the heavy box's
/// -x face, starting touching it (as the heavy box scenes: no impact): 3 s to settle, then 2 s measured.
inline press pressed(target t, double angle_deg, std::vector<physics_override> overrides = {}) {
  const physics_params base = shipped_physics();
  const double r = base.robot.body_radius_mm();
  std::string bodies;
  if (t == target::wall) {
    bodies = robot(550, r, -90 + angle_deg);
  } else {
    bodies = robot(box_x - base.heavy_box_size_x_mm / 2 - r, box_y, angle_deg) +
             fmt::format("[[boxes]]\nkind = \"heavy\"\nx_mm = {}\ny_mm = {}\n", box_x, box_y);
  }
  world w(shipped(bodies, overrides), 1);
  const pose box_start = t == target::heavy_box ? w.box_pose(0) : pose{};
  const int settle = static_cast<int>(std::lround(3 / w.cycle_s())), measure = static_cast<int>(std::lround(2 / w.cycle_s()));
  const double per_pulse = w.model(0).mm_per_pulse;
  auto go = [&] {
    w.robot(0).set_wheel_speeds(push_mm_s, push_mm_s);
    w.step();
  };
  press p;
  const double threshold = sbs::recognizer_params{}.stall_threshold;
  auto enc = w.robot(0).read_sensors().encoders;
  // Both wheels still in a cycle, as the recognizer reads them; `enc` becomes the cycle's end.
  auto still = [&] {
    const auto now = w.robot(0).read_sensors().encoders;
    const bool s = std::abs(now[0] - enc[0]) < threshold && std::abs(now[1] - enc[1]) < threshold;
    enc = now;
    return s;
  };
  int moved_last = 0;  // the last cycle (1-based) in which a wheel turned
  for (int c = 1; c <= settle; ++c) {
    go();
    if (!still()) moved_last = c;
  }
  const pose start = w.robot_pose(0);
  const auto first = enc;
  for (int c = 1; c <= measure; ++c) {
    go();
    if (still())
      ++p.still_cycles;
    else
      moved_last = settle + c;
  }
  p.cycles = measure;
  if (p.stopped()) p.still_from_s = moved_last * w.cycle_s();
  for (int i = 0; i < 2; ++i) p.wheel_mm[i] = (enc[i] - first[i]) * per_pulse;
  const pose end = w.robot_pose(0);
  p.slid_mm = std::hypot(end.x_mm - start.x_mm, end.y_mm - start.y_mm);
  p.turned_deg = end.heading_deg - start.heading_deg;
  p.end_angle_deg = end.heading_deg - (t == target::wall ? -90 : 0);
  if (t == target::heavy_box)
    p.box_mm = std::hypot(w.box_pose(0).x_mm - box_start.x_mm, w.box_pose(0).y_mm - box_start.y_mm);
  return p;
}

}  // namespace sbs::sim::world_range_scenes
