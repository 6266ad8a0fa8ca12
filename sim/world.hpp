#pragma once
// The simulated arena: a Box2D world with the walled table, the lamp, boxes and Kheperas.
// Time is simulated: step() advances one control cycle (scenario physics.control_cycle_s,
// default 100 ms, a whole number of Box2D steps of physics.step_s) as fast as the machine allows.
// Coordinates: mm from the table's bottom-left corner, x toward the goal (right) wall,
// y up; headings/angles in degrees counterclockwise from +x.
// Same scenario + same seed => the same run, bit for bit (state_hash() checks it).
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/robot.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// A body's place on the table.
struct pose {
  double x_mm = 0, y_mm = 0;  ///< centre, mm from the bottom-left corner
  double heading_deg = 0;     ///< robots: facing; boxes: rotation; deg CCW from +x, in (-180, 180]
};

/// What became of a robot. Indices never change: a removed robot keeps its index.
enum class robot_state {
  active,   ///< in the world, obeys its commands
  removed,  ///< taken off the table (timed event); its body is gone, commands are ignored
  broken,   ///< stays where it is as an obstacle; wheels held still, commands ignored
};

/// One timed event that fired during the last step() (for the runner's log).
struct fired_event {
  double time_s = 0;        ///< the event's scheduled time
  event_action action = event_action::add_robot;
  std::string target;       ///< robot or box name
  std::size_t index = 0;    ///< robot index (robot events) or box index (box events)
};

/// The world. Not copyable; one per run; one thread drives it (but see prepare_reads()).
class world {
 public:
  /// Builds the table and places the scenario's robots and boxes (random parts drawn from
  /// `seed` with the scenario's clearances). Throws scenario_error if placement fails.
  world(const scenario& s, std::uint64_t seed);
  ~world();
  world(const world&) = delete;
  world& operator=(const world&) = delete;

  /// Advances one control cycle: events with time_s <= time_s() fire first (see events()),
  /// then physics runs its steps, then time advances by cycle_s(). Wheel commands given
  /// before the call apply throughout the cycle.
  void step();
  /// Simulated time, s, since the start (0 before the first step).
  double time_s() const;
  /// The control cycle, s (the scenario's physics.control_cycle_s).
  double cycle_s() const;
  /// The scenario's time limit has been reached.
  bool time_up() const;

  /// Number of robots ever in the world, removed ones included. Grows when an add_robot
  /// event fires: the runner must check after each step and start a controller for the new.
  std::size_t robot_count() const;
  /// The simulated robot i (0-based): sbs::robot's read_sensors() / set_wheel_speeds().
  /// Sensors are computed lazily, once per cycle, on the first read. Valid for the world's
  /// life, also once removed (then it reads zeros/dark and ignores commands).
  sbs::robot& robot(std::size_t i);
  /// Readies what every robot's sensor read of this cycle shares (the lamp occluders), so that
  /// several threads may then call read_sensors() of different robots at once; each reading is
  /// the same as on one thread. Nothing else may be called until they are done.
  void prepare_reads();
  /// Runs f(i) for every i < n, on any threads, and returns when all are done.
  using parallel_for = std::function<void(std::size_t n, const std::function<void(std::size_t)>& f)>;
  /// Lets step() share its per-robot part out with `run` in worlds of parallel_robots_min
  /// robots or more: which robots move outside the solver this cycle and their planned paths
  /// (each reads the world at the cycle's start and writes only its own plan), and Box2D's
  /// island solves of each step (each writes only its own island's bodies), so the run is
  /// the same for any threads. Empty (the default): one thread. `run` must outlive its use.
  void set_parallel_for(parallel_for run);
  /// From this many robots step() uses the parallel_for (a hand-off costs microseconds).
  static constexpr std::size_t parallel_robots_min = 48;
  const std::string& robot_name(std::size_t i) const;
  robot_state state(std::size_t i) const;
  /// Pose of robot i (the last pose for a removed robot).
  pose robot_pose(std::size_t i) const;
  /// Robot i's model (its body, drive, sensors, limits): the scenario's own (physics.robot
  /// with the [physics] keys) or the one its [[robots]] table names (`model = "e-puck"`).
  const robot_model& model(std::size_t i) const;
  /// The wheel speeds last commanded to robot i, mm/s [left, right] (after clamping).
  std::array<double, 2> wheel_command(std::size_t i) const;

  /// Number of boxes ever in the world, removed ones included (indices never change).
  std::size_t box_count() const;
  const std::string& box_name(std::size_t j) const;
  box_kind kind(std::size_t j) const;
  /// The box is on the table (not removed by an event).
  bool box_present(std::size_t j) const;
  pose box_pose(std::size_t j) const;
  /// Box size, mm [along its own x, along its own y].
  std::array<double, 2> box_size_mm(std::size_t j) const;
  /// The box touches the goal (right) wall, within physics.goal_tolerance_mm.
  bool box_at_goal(std::size_t j) const;
  /// Every present box is at the goal (false when no box is present).
  bool all_boxes_at_goal() const;
  /// How many times a box at the goal was put back on the table
  /// (placement.replace_boxes_at_goal; 0 otherwise).
  std::size_t boxes_replaced() const;

  /// The events that fired during the last step(), in order.
  const std::vector<fired_event>& events() const;

  /// A hash of the whole state (time, every body's position, angle and velocities bit for
  /// bit, encoders, PRNG state). Equal runs give equal hashes.
  std::uint64_t state_hash() const;

  /// Robot-cycles moved outside Box2D's solver so far (physics.robots_outside_solver), and of them the ones a
  /// contact began in anyway (then Box2D took the robot over mid-cycle; the clearance makes
  /// it rare).
  std::size_t free_robot_cycles() const;
  std::size_t free_robot_cycles_interrupted() const;

  /// The scenario as loaded (arena size, lamp position, constants) for plots and traces.
  const scenario& scene() const;

  struct impl;  ///< implementation detail (sim/world.cpp)

 private:
  std::unique_ptr<impl> impl_;
};

}  // namespace sbs::sim
