#pragma once
// The loop that drives one controller per robot on the simulated world, and what a run
// yields: success, time to success, per robot the situations it went through and for how
// long, how often each behavior fired. No printing; the same rules, scenario and seed give
// the same result. `sbs run` and `sbs experiment` are built on run_scenario().
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "runtime/controller.hpp"
#include "sim/line_watch.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace sbs::sim {

/// One robot in one cycle, for the per-cycle hook (trace writers, live views).
struct cycle_view {
  std::size_t robot = 0;          ///< robot index in the world
  const std::string& name;        ///< its name ("r1")
  const cycle_record& record;     ///< what its controller did
  const controller& ctl;          ///< whose rules() name the record's indices
  pose where;                     ///< its pose at the start of the cycle (when the frame was read)
  const sensor_frame& frame;      ///< the readings its controller decided from
};

/// How to run.
struct run_options {
  /// Simulated time limit, s; 0 = the scenario's time_limit_s.
  double time_limit_s = 0;
  /// End the run as soon as every present box is at the goal (the paper's task).
  bool stop_at_success = true;
  /// Keep every robot's and box's path (one point per cycle) in run_result, for plots.
  bool keep_paths = false;
  /// Checked every cycle (SIGINT); the run ends early, result.interrupted set.
  const std::atomic<bool>* stop = nullptr;
  /// Called for every robot every cycle, after its controller ran.
  std::function<void(const cycle_view&)> on_cycle;
  /// Called at every cycle boundary, before the sensors are read; return new rules to swap
  /// them into every controller (hot reload), nullptr to keep the present ones. Return false
  /// from after_step to end the run.
  std::function<std::shared_ptr<const compiled_rules>()> reload;
  /// Called after each world step with the simulated time; return false to end the run.
  std::function<bool(double time_s)> after_step;
  /// Called after each world step (a cycle boundary), before after_step, with the world as it
  /// now is: live views read box and robot poses here. Must not change the world.
  std::function<void(world&)> on_step;
  /// Called once with the world set up, before the first cycle (`sbs compare` fingerprints
  /// the start poses with it).
  std::function<void(const world&)> on_start;
  /// Watch for lines of robots after every step (sim/line_watch.hpp, the scenario's [line]
  /// keys) into run_result::line_events, and with keep_paths every cycle's (line_frames). Off
  /// by default: it grids the robots once a cycle, which a swarm run needs not pay for.
  bool watch_lines = false;
  /// With watch_lines: called after each step, before on_step, with the lines that hold now
  /// and have been counted (held line.min_hold_s): what a live view marks.
  std::function<void(const std::vector<line_chain>&)> on_lines;
  /// Threads that compute the robots' sensor frames and run their controllers each cycle
  /// (1 = the calling thread alone). Every outcome is the same for any count: each robot's
  /// frame and decision depend only on the world at the cycle's start and its own state.
  int threads = 1;
};

/// A situation change of one robot.
struct situation_change {
  double time_s = 0;
  std::string from, to;  ///< situation names ("S4" -> "S1")
};

/// One robot's run.
struct robot_summary {
  std::string name;
  std::string model;                            ///< its robot model's name ("khepera", "e-puck")
  double diameter_mm = 0;                       ///< its body's diameter, mm (plots draw it so)
  double active_s = 0;                          ///< time its controller ran, s
  double added_s = 0;                           ///< when it was put on the table, s (0 or an event's time)
  bool on_table_at_end = true;                  ///< false if a timed event removed it
  std::map<std::string, double> situation_s;    ///< time spent in each situation, s
  std::vector<situation_change> changes;        ///< in order; the first entry's `from` is ""
  std::map<std::string, long> behavior_fired;   ///< selections per behavior ID ("default" too)
  long pause_cycles = 0;                        ///< cycles in the recognizer's pause
  long still_cycles = 0;                        ///< cycles its wheels were still (M can be checked)
  /// Cycles another active robot's body was within sensing range (edge to edge <= this robot's
  /// model's proximity_reach_mm: Khepera 50 mm, e-puck 35), and of those, cycles our wheels were
  /// still: the chances to notice it (design note, docs/simulator.md).
  long near_cycles = 0, near_still_cycles = 0;
  /// Share of active time in situation `s`, 0..1.
  double share(const std::string& s) const {
    auto it = situation_s.find(s);
    return it == situation_s.end() || active_s <= 0 ? 0 : it->second / active_s;
  }
};

/// A point of a path.
struct path_point {
  double time_s = 0;
  pose where;
  int situation = -1;  ///< robots: index into the rules' situations (-1 for boxes)
  /// Robots: the behavior whose action ran, index into run_result::behavior_ids; -1 the
  /// default action, -2 the recognizer's pause (boxes: -1).
  int behavior = -1;
};

/// What a run gives.
struct run_result {
  bool success = false;                ///< every present box reached the goal
  std::optional<double> success_s;     ///< when, s (simulated)
  double end_s = 0;                    ///< simulated time at the end, s
  long cycles = 0;
  bool interrupted = false;            ///< ended by the stop flag or a hook
  std::size_t boxes_present = 0, boxes_at_goal = 0;
  std::vector<robot_summary> robots;
  std::vector<std::string> situation_names;  ///< of the rules at the end, index = path_point::situation
  std::vector<std::string> behavior_ids;     ///< of the rules at the end, index = path_point::behavior
  /// keep_paths only: per robot / per box, one point per cycle.
  std::vector<std::vector<path_point>> robot_paths, box_paths;
  std::vector<std::array<double, 2>> box_sizes_mm;  ///< per box, its size (for plots)
  /// watch_lines only: the line events (counted lines, in order of onset), and with keep_paths
  /// the boundaries at which a counted line held, in time order.
  bool lines_watched = false;
  std::vector<line_event> line_events;
  std::vector<line_frame> line_frames;
};

/// The rules' `cycle` and the world's physics.control_cycle_s differ (sbs run, sbs experiment:
/// exit 1). what() gives both values: "the rules' recognizer cycle = 200 ms, but scenario
/// 'sim/scenarios/s1.toml' has physics.control_cycle_s = 0.1 s (100 ms): make them equal ...".
class cycle_mismatch : public scenario_error {
 public:
  using scenario_error::scenario_error;
};

/// Throws cycle_mismatch unless `rules` run on the cycle of `scen`'s robot model (within 1 us).
void check_cycle(const compiled_rules& rules, const scenario& scen);

/// Runs `rules` on `scen` from `seed`: every controller drives the scenario's robot model
/// (physics.wheel_base_mm, ...). Throws scenario_error if the scenario cannot be set up,
/// cycle_mismatch (also on a hot reload) when the rules' cycle is not the world's; robot_error
/// never (simulated robots do not fail).
run_result run_scenario(const compiled_rules& rules, const scenario& scen, std::uint64_t seed,
                        const run_options& options = {});
/// The same, sharing the rules without copying them (and allowing hot reload).
run_result run_scenario(std::shared_ptr<const compiled_rules> rules, const scenario& scen,
                        std::uint64_t seed, const run_options& options = {});

}  // namespace sbs::sim
