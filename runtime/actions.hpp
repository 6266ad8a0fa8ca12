#pragma once
// Stage 4 of a control cycle: an action (a sequence of motor primitives) -> wheel commands,
// one per cycle, until the action ends (docs/language.md, "actions"). A durative action runs to
// its end; the controller keeps the recognizer watching meanwhile.
#include <vector>

#include "lang/model.hpp"
#include "runtime/robot_model.hpp"
#include "runtime/robot.hpp"

namespace sbs {

/// Two wheel speeds, mm/s, positive = forward.
struct wheel_command {
  double left_mm_s = 0;
  double right_mm_s = 0;
};

/// Runs one action. Holds its own copy of the steps, so the rules may be swapped (hot reload)
/// while it runs: it finishes as it began.
class action_runner {
 public:
  /// Starts `a`. `toward_deg` is where turn-toward(robot) turns, degrees counterclockwise
  /// (0 when no robot was ever sensed), evaluated when that step begins via the callback below.
  void start(const action_def& a);
  bool running() const { return step_ < steps_.size(); }
  void cancel() { steps_.clear(), step_ = 0; }

  /// The command for the cycle that begins with frame `f`, or false when the action has ended
  /// (at this frame: a turn that reached its angle) and nothing is commanded.
  /// `toward_deg` is the direction of the last sensed robot, degrees, for turn-toward(robot).
  bool next(const sensor_frame& f, const robot_model& g, double cycle_s, double toward_deg,
            wheel_command& out);

 private:
  void begin_step(const sensor_frame& f, const robot_model& g, double cycle_s, double toward_deg);
  std::vector<motor_step> steps_;
  size_t step_ = 0;
  bool begun_ = false;
  int cycles_left_ = 0;                    ///< drive, stop: cycles still to command
  double turn_sign_ = 1, turn_speed_ = 0;  ///< turn: +1 counterclockwise; wheel speed, mm/s
  double turn_target_mm_ = 0;              ///< turn: wheel travel to do, mm
  double turn_deadline_s_ = 0;             ///< turn: frame time at which it ends anyway
  std::int32_t start_enc_[2]{};
};

/// Wheel travel (mm, each wheel) of a turn on the spot by `angle_deg`: angle * wheelbase / 2.
double turn_travel_mm(double angle_deg, const robot_model& g);

}  // namespace sbs
