#pragma once
// The Khepera's geometry as the runtime needs it (khepera.md): how far the wheels travel for a
// turn, and which way each sensor faces. Documented defaults; a different robot passes its own.
#include <array>

namespace sbs {

/// The robot's body, as far as actions and percepts depend on it.
struct robot_geometry {
  /// Distance between the wheels' contact points, mm (Khepera: about 53; Webots says 52).
  /// A turn on the spot by angle a (rad) is a wheel travel of a * wheelbase / 2 on each wheel.
  double wheelbase_mm = 53.0;
  /// Wheel travel per encoder pulse, mm (Khepera: 0.08).
  double mm_per_pulse = 0.08;
  /// Direction each sensor faces, degrees counterclockwise from forward (khepera.md's table).
  /// turn-toward(robot) turns to the mean direction of the group where a robot was sensed.
  std::array<double, 8> sensor_facing_deg{85, 45, 0, 0, -45, -85, 180, 180};
  /// Wheel speed of a turn when the action does not give one, mm/s (typical 40-100).
  double default_turn_speed_mm_s = 80.0;
  /// A turn that has not reached its angle after this factor times its nominal duration, plus
  /// turn_timeout_extra_s, ends anyway: a stalled turn (a robot wedged in a corner) must not
  /// freeze the controller.
  double turn_timeout_factor = 2.0;
  double turn_timeout_extra_s = 1.0;  ///< s, see turn_timeout_factor
};

}  // namespace sbs
