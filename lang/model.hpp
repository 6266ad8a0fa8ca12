#pragma once
// The checked model of a .sbs file: every name resolved to an index, every quantity in SI-ish
// base units (seconds, mm, mm/s, degrees, raw readings). Produced by the checker, consumed by
// the table compiler, lint, fmt-free tools, and the runtime. Plain data: no behaviour beyond
// look-ups, so any stage (or a test) can build one by hand.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "expr.hpp"
#include "source.hpp"

namespace sbs {

/// A direction: the indices (0..7 on a Khepera) of the sensors in it. Paper: forward = 1 2 3 4.
struct sensor_group {
  std::string name;
  std::vector<int> sensors;
  source_pos pos;
};

/// The built-in percept kinds a state can be bound to (docs/language.md, "states").
enum class percept_kind { object, light, no_light, no_rotation, robot, robot_leaving };

/// A proposition computed every cycle from the sensors.
struct state_def {
  std::string name;
  percept_kind kind = percept_kind::object;
  int group = -1;  ///< index into model::groups; -1 for no-light and no-rotation
  source_pos pos;
};

/// `never EXPR`: no real reading makes EXPR true (domain knowledge for lint).
struct never_decl {
  expr condition;  ///< over state indices
  source_pos pos;
};

/// Motor primitives (docs/language.md, "actions").
enum class primitive { drive, turn, turn_toward_robot, stop };

/// The longest duration a file may give (`for D`, a recognizer time), s: a day. Robots run in
/// control cycles, and a day is 864,000 of the paper's; longer ones are mistakes, not plans.
inline constexpr double max_duration_s = 86400;

/// One step of an action.
struct motor_step {
  primitive kind = primitive::stop;
  double left_mm_s = 0;   ///< drive: left wheel speed, mm/s (Khepera: -1016..1016, typical 40-120)
  double right_mm_s = 0;  ///< drive: right wheel speed, mm/s
  double angle_deg = 0;   ///< turn: angle, degrees, positive = counterclockwise (left)
  double speed_mm_s = 0;  ///< turn, turn-toward: wheel speed while turning, mm/s; 0 = default
  double duration_s = 0;  ///< `for D`, seconds; 0 = one cycle (drive, stop) or until done (turn)
  source_pos pos;
};

/// A named action: steps run in order; a durative action runs to its end.
struct action_def {
  std::string name;
  std::vector<motor_step> steps;
  source_pos pos;
};

/// A proximity level written as a distance (`object-threshold = 20 mm`): "a reading at or above
/// what an object at this distance gives". Kept as written; each robot model's proximity curve
/// turns it into raw counts (runtime/proximity_levels.hpp), so one file fits several robots.
struct proximity_distance {
  double mm = 0;   ///< the distance, mm
  source_pos pos;  ///< where the quantity is written, for messages
};

/// The recognizer's parameters (docs/language.md, "recognizer"), in base units. Defaults are the
/// paper's where it gives them, else measured choices documented in docs/.
struct recognizer_params {
  double cycle_s = 0.1;             ///< control cycle, s (paper: 100 ms)
  double t_M_s = 300;               ///< not-M after this long without M, s (paper: 300 s)
  int t_T = 10;                     ///< not-T after this many unmovable collisions in a row (paper: 10)
  double object_threshold = 450;    ///< raw proximity: object present (450 ~ 20 mm, docs/khepera.md)
  double presence_threshold = 200;  ///< raw proximity: a sensed robot is still there
  /// object-threshold / presence-threshold written in mm: when set, the raw field above is
  /// not used; the robot's curve gives it (runtime/proximity_levels.hpp, raw_params).
  std::optional<proximity_distance> object_threshold_mm, presence_threshold_mm;
  double change_threshold = 60;     ///< raw proximity change in one cycle that reveals a robot
  double light_tolerance = 30;      ///< raw light spread under which all directions are "the same"
  bool light_tolerance_is_percent = false;  ///< light_tolerance given in % of the darkest reading
  double stall_threshold = 2;       ///< encoder pulses per cycle under which a wheel is still
  int leaving_window = 10;          ///< cycles robot-leaving stays true
  int push_cycles = 5;              ///< cycles of forward contact with turning wheels for T
  /// Wheel travel, mm, during one unbroken forward contact beyond which the object must have
  /// moved with the robot (it was within ~20 mm when the contact began): with push_cycles it
  /// tells a pushed box from a wall being approached. Typical 25-40 mm.
  double push_travel_mm = 30;
  /// The recognizer's own pause (docs/runtime.md): every `pause_every_s` of driving, at an
  /// action boundary, the robot stands still `pause_s` so that M can be checked (M is only
  /// checked while the wheels are still). 0 = never (the paper's robots as written).
  double pause_every_s = 0;         ///< s between pauses; typical 5-20 s; 0 = off
  double pause_s = 0.5;             ///< s a pause lasts; typical 0.3-1 s
  /// Raw ambient-light change in one cycle, wheels still, that reveals another robot: a robot
  /// crossing between the lamp and a sensor shades it (robots are opaque, AS-1: nothing else
  /// moves). 0 = off (M from the proximity sensors only). Typical 100-200 (noise ~3%).
  double light_change_threshold = 0;
  /// The sensor group whose forward contact T watches for a pushed box (push-cycles,
  /// push-travel): `push-group = forward`, a group of the sensors section.
  std::string push_group = "forward";
};

/// A situation: an expression over M and T (variables var_M, var_T) and the set it activates.
struct situation_def {
  std::string name;
  expr condition;
  int set = -1;  ///< index into model::sets
  std::string description;
  source_pos pos;
};

/// An IF-THEN behavior. Its ID is unique in the file; `number` orders behaviors.
struct behavior_def {
  std::string id;   ///< e.g. "B-12"
  int number = 0;   ///< the digits after the last '-': 12
  expr condition;   ///< over state indices
  int action = -1;  ///< index into model::actions
  std::string description;
  int declared_in = -1;         ///< index into model::sets
  std::vector<int> propositions;  ///< condition.variables(): its size decides conflicts
  source_pos pos;
};

/// The paper's conflict rule, the one definition the checker and lint order members by: `x`
/// goes before `y` when its IF part has more distinct propositions, or as many and a smaller
/// number. (reference.cpp keeps its own copy on purpose: it is the independent oracle.)
inline bool takes_precedence(const behavior_def& x, const behavior_def& y) {
  if (x.propositions.size() != y.propositions.size())
    return x.propositions.size() > y.propositions.size();
  return x.number < y.number;
}

/// A situated behavior set (SBS).
struct behavior_set {
  std::string name;
  std::string description;
  int extends = -1;          ///< index into model::sets, or -1
  std::vector<int> own;      ///< behaviors declared in this set, in file order
  std::vector<int> members;  ///< all behaviors incl. inherited, in precedence order:
                             ///< more propositions first, then smaller number
  source_pos pos;
};

/// The whole checked file.
struct model {
  std::string file;  ///< the path it was read from, for diagnostics
  std::vector<sensor_group> groups;
  std::vector<state_def> states;
  std::vector<never_decl> nevers;
  std::vector<action_def> actions;
  recognizer_params params;
  std::vector<situation_def> situations;
  int initial_situation = -1;  ///< index into situations (paper: S4)
  std::vector<behavior_set> sets;
  std::vector<behavior_def> behaviors;
  int default_action = -1;  ///< index into actions (paper: go-ahead)

  /// The situation covering (M, T); -1 if none (the checker makes sure one exists).
  int situation_of(bool M, bool T) const {
    state_vector v = (M ? 1u : 0u) | (T ? 2u : 0u);
    for (size_t i = 0; i < situations.size(); ++i)
      if (situations[i].condition.eval(v)) return static_cast<int>(i);
    return -1;
  }
  int find_state(std::string_view n) const { return find(states, n); }
  int find_action(std::string_view n) const { return find(actions, n); }
  int find_set(std::string_view n) const { return find(sets, n); }
  int find_group(std::string_view n) const { return find(groups, n); }
  int find_situation(std::string_view n) const { return find(situations, n); }
  int find_behavior(std::string_view id) const {
    for (size_t i = 0; i < behaviors.size(); ++i)
      if (behaviors[i].id == id) return static_cast<int>(i);
    return -1;
  }

 private:
  template <class V>
  static int find(const V& v, std::string_view n) {
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace sbs
