#pragma once
// The one robot model: a Khepera's body, drive, sensors and control cycle as the simulator,
// the controller and the serial driver all see them (docs/khepera.md). Built once (sim: from the
// scenario's physics keys, sim/physics_key_table.hpp; real robot: the driver's defaults, which are the
// defaults here) and handed to the world, the controller and the Khepera driver, so that a
// scenario's `physics.wheel_base_mm = 45` is also the wheel base the controller turns with.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace sbs {

/// Where one IR sensor sits on the body. Robot frame: x forward, y left, mm.
struct sensor_mount {
  double x_mm = 0, y_mm = 0;  ///< position, mm
  double facing_deg = 0;      ///< direction it faces, deg counterclockwise from forward
};

/// Which serial protocol the robot speaks: the Khepera's (docs/khepera.md) or the e-puck's ASCII
/// "advanced sercom" (docs/khepera.md, "The e-puck").
enum class serial_dialect { khepera, epuck };

/// A sensor's reading against distance, piecewise linear through its points.
struct response_curve {
  std::vector<double> distance_mm;  ///< mm, increasing
  std::vector<double> reading;      ///< raw counts at those distances; 0 beyond the last
};

/// A two-wheeled round robot. The defaults are the Khepera I (docs/khepera.md); robots/*.toml hold
/// it as data (runtime/robot_model_file.hpp), robots/khepera.toml these very values.
struct robot_model {
  /// Name of the robot ("khepera", "e-puck"), for messages.
  std::string name = "khepera";
  /// Body, a circle, mm across (Khepera: 55).
  double body_diameter_mm = 55;
  /// Distance between the wheels' contact points, mm (Khepera: about 53; Webots says 52).
  /// A turn on the spot by angle a (rad) is a wheel travel of a * wheel_base_mm / 2 a wheel.
  double wheel_base_mm = 53;
  /// Wheel travel of one encoder pulse, mm (Khepera: 0.08; about 600 pulses a turn).
  double mm_per_pulse = 0.08;
  /// The 8 IR sensors (proximity and ambient light), numbered as the robot numbers them,
  /// clockwise from the left side (Webots' Khepera1 model). The paper groups them:
  /// forward = 1-4, back = 6-7, left = 0, right = 5.
  std::array<sensor_mount, 8> sensors{{
      {12, 24.5, 85},    // 0 left
      {21, 18.5, 45},    // 1 front-left
      {27, 7.5, 0},      // 2 front, left of centre
      {27, -7.5, 0},     // 3 front, right of centre
      {21, -18.5, -45},  // 4 front-right
      {12, -24.5, -85},  // 5 right
      {-26, -9, 180},    // 6 back-right
      {-26, 9, 180},     // 7 back-left
  }};
  /// Speed step, mm/s: wheel speeds are whole multiples of it (a Khepera's speed unit, one
  /// encoder pulse per 10 ms = 8 mm/s; the serial D command counts in it). 0 = not quantized
  /// (simulation only).
  double speed_step_mm_s = 8;
  /// Wheel speed limit, mm/s: commands saturate at +-this (Khepera: 127 steps = 1016 mm/s).
  double max_wheel_speed_mm_s = 1016;
  /// Control cycle, s: one sensor frame and one wheel command a cycle (paper: 100 ms). A rule
  /// file's `cycle` must equal it (sim/runner.cpp checks).
  double control_cycle_s = 0.1;
  /// Largest IR reading (proximity and ambient light), raw: the Khepera's converters are
  /// 10-bit, 0..1023 (runtime/robot.hpp). The simulated sensors clamp to it; it bounds a raw
  /// threshold `sbs improve` may try.
  int ir_reading_max = 1023;

  /// The robot's own number of the sensor at each index above (the reply position of its
  /// N/O readings): index i is sensors[i] as the runtime numbers it, channel sensor_channels[i]
  /// on the wire. The Khepera: the identity; the e-puck numbers clockwise from the front, so
  /// its file maps its sensors onto the Khepera's order and rule files keep their groups.
  std::array<int, 8> sensor_channels{{0, 1, 2, 3, 4, 5, 6, 7}};

  // --- the body as physics sees it (a scenario's [physics] keys robot_mass_g, wheel_force_max_n,
  // the proximity_* and light_* curves and light_dark_reading set these, sim/physics_key_table.hpp) ---
  /// Whole robot, g (Khepera: about 70).
  double body_mass_g = 70;
  /// Wheel diameter, mm (Khepera: about 15.5).
  double wheel_diameter_mm = 15.5;
  /// The drive's strength: the traction limit of ONE wheel, the most the motor and tyre push
  /// with when the wheel is held, N (the robot pushes at most twice this). Khepera 0.15: one
  /// robot pushes a light box (0.08 N of table friction) but stalls against the heavy one
  /// (0.39 N), two move it (docs/khepera.md: a Khepera stalls against what it cannot move; AS-2).
  double wheel_force_max_n = 0.15;
  /// Proximity (reflected IR) against distance to a white wall (docs/khepera.md, Khepera II), raw
  /// 0..ir_reading_max; beyond the last distance 0 (nothing sensed).
  response_curve proximity_curve{{0, 8, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 120},
                                 {1023, 1023, 1000, 450, 275, 190, 150, 125, 110, 100, 90, 80, 0}};
  /// The proximity sensors' reach, mm edge to edge: another robot's (or a box's) body this near
  /// counts as within sensing range in a run's statistics (sim/runner.hpp, near_cycles). Khepera:
  /// 50, where its curve reads 150, the paper's presence-threshold. Less than curve_zero_mm.
  double proximity_reach_mm = 50;
  /// Ambient light facing the lamp against distance to it, 50 W lamp (docs/khepera.md); LOWER is
  /// brighter.
  response_curve light_curve{{0, 75, 100, 200, 400, 550, 750, 900, 1500},
                             {20, 75, 100, 250, 375, 400, 425, 450, 500}};
  /// Ambient light reading facing away from the lamp or in the dark, raw (Khepera: 500).
  double light_dark_reading = 500;

  // --- the serial link ---
  /// The protocol it speaks.
  serial_dialect dialect = serial_dialect::khepera;
  /// Its usual line rate, baud (Khepera: 38400; `sbs run --baud` overrides).
  int default_baud = 38400;

  // --- how the controller drives this body (tuning, not measured facts) ---
  /// Wheel speed of a turn when the action does not give one, mm/s (typical 40-100).
  double default_turn_speed_mm_s = 80;
  /// A turn that has not reached its angle after this factor times its nominal duration, plus
  /// turn_timeout_extra_s, ends anyway: a stalled turn (a robot wedged in a corner) must not
  /// freeze the controller.
  double turn_timeout_factor = 2;
  double turn_timeout_extra_s = 1;  ///< s, see turn_timeout_factor

  /// Body radius, mm.
  constexpr double body_radius_mm() const { return body_diameter_mm / 2; }
  /// The largest speed in steps (Khepera: 127, the D command's range); 0 when not quantized.
  constexpr int max_speed_steps() const {
    return speed_step_mm_s > 0 ? static_cast<int>(max_wheel_speed_mm_s / speed_step_mm_s + 1e-9) : 0;
  }
  /// mm/s -> whole speed steps: rounded to the nearest, saturated at +-max_speed_steps();
  /// NaN gives 0. Needs speed_step_mm_s > 0.
  int speed_steps(double mm_s) const {
    if (!(speed_step_mm_s > 0) || std::isnan(mm_s)) return 0;
    const double lim = max_speed_steps();
    return static_cast<int>(std::clamp(std::round(mm_s / speed_step_mm_s), -lim, lim));
  }
  /// A commanded speed saturated at +-max_wheel_speed_mm_s, mm/s, not rounded to the step (the
  /// controller's command; the driver and the simulator then quantize()); not finite gives 0.
  double saturate(double mm_s) const {
    return std::isfinite(mm_s) ? std::clamp(mm_s, -max_wheel_speed_mm_s, max_wheel_speed_mm_s) : 0;
  }
  /// A commanded speed as the robot runs it, mm/s: saturated at the limit, then rounded to the
  /// speed step (when there is one); not finite gives 0.
  double quantize(double mm_s) const {
    if (!std::isfinite(mm_s)) return 0;
    mm_s = std::clamp(mm_s, -max_wheel_speed_mm_s, max_wheel_speed_mm_s);
    if (speed_step_mm_s > 0) mm_s = std::round(mm_s / speed_step_mm_s) * speed_step_mm_s;
    return mm_s;
  }
};

/// "khepera" or "e-puck".
inline const char* to_string(serial_dialect d) { return d == serial_dialect::epuck ? "e-puck" : "khepera"; }

}  // namespace sbs
