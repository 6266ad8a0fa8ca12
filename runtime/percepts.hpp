#pragma once
// Stage 1 of a control cycle: a sensor frame -> the declared states (docs/language.md, "states").
// Also what the recognizer needs from the same frame (wheel travel, a robot appearing).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lang/model.hpp"
#include "runtime/robot_model.hpp"
#include "runtime/robot.hpp"

namespace sbs {

/// What one cycle's frame says, beyond the state bits.
struct percept_result {
  state_vector states = 0;               ///< bit i = model::states[i]
  std::array<int, 2> encoder_delta{};    ///< pulses since the previous frame [left, right]; 0 on the first
  bool has_previous = false;             ///< false on the first frame: no change can be seen yet
  bool wheels_still = false;             ///< both |encoder_delta| < stall-threshold (stopped or stalled)
  bool motors_commanded = false;         ///< the command in force since the previous frame was not 0, 0
  bool stalled = false;                  ///< no-rotation: commanded to move, wheels still
  bool robot_appeared = false;           ///< some robot(g) turned true this cycle (the recognizer's M)
  /// An ambient-light reading changed by light-change-threshold or more while the wheels were
  /// still: a robot crossed the lamp's line to that sensor (also the recognizer's M).
  bool light_changed = false;
  int forward_max = 0;                   ///< highest proximity reading of the forward group, raw
  /// Lowest reading of the forward group's sensors that face within 30 deg of straight ahead
  /// (2 and 3 on a Khepera): a pushed box (70 mm wide) covers both; a wall met at a slant,
  /// that the robot slides along, is much nearer one than the other.
  int front_min = 0;
};

/// The percepts' memory from one cycle to the next: the previous frame, which groups sense a
/// robot, how long ago one left. One per robot; never shared.
class percepts {
 public:
  /// Computes the states of `m` from `f`. `commanded_left/right` are the wheel speeds (mm/s)
  /// in force since the previous frame (no-rotation needs to know the motors were asked to move).
  /// `p` are the parameters as the robot runs them (raw thresholds: controller::params(); a
  /// threshold written in mm is only in m.params as mm, so m.params fits raw files alone).
  percept_result update(const model& m, const recognizer_params& p, const sensor_frame& f,
                        double commanded_left_mm_s, double commanded_right_mm_s,
                        const robot_model& g = {});

  /// The group (index into the current model's groups) where another robot was last sensed,
  /// or -1 if none ever was: turn-toward(robot) turns toward it.
  int last_robot_group() const { return last_robot_group_; }

  /// Carries the per-group memory over to a new model (hot reload): groups are matched by name.
  void rebind(const model& old_model, const model& new_model);

  /// Sensor indices of the group whose contact the recognizer watches for T: the recognizer
  /// parameter `push-group` (default `forward`), else the paper's 1 2 3 4.
  static std::vector<int> forward_sensors(const model& m);

 private:
  std::optional<sensor_frame> prev_;
  std::vector<char> robot_on_;    ///< per group: robot(g) last cycle
  std::vector<int> leaving_left_; ///< per group: cycles robot-leaving(g) stays true
  std::vector<char> robot_now_;   ///< per group: robot(g) this cycle (update()'s scratch, kept to reuse)
  int last_robot_group_ = -1;
  bool still_before_ = false;  ///< the wheels were still over the previous cycle too
};

}  // namespace sbs
